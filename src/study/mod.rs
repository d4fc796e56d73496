//! Studies built on the drivers: the Chang–Springer bend-strength table and the cross-driver
//! comparison.
pub mod chang_springer;
pub mod compare;
pub mod table_compare;
