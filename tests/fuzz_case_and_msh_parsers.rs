//! Deterministic mutation fuzzing of the two parsers of user input (issue 13 item 5), in the
//! suite because cargo-fuzz needs a nightly toolchain, which this project does not use.
//!
//! Seeds: every shipped case file (`cases/**/*.toml`) and the Gmsh test meshes
//! (`tests/data/gmsh/*.msh`). Each round takes a seed and applies 1–4 mutations drawn by a
//! fixed-seed generator (xorshift64*): flip a byte, delete, duplicate or move a span, insert a
//! token from a dictionary of the formats' troublemakers (`nan`, `inf`, `-1`, `1e308`,
//! `18446744073709551616`, `"`, `[[loads]]`, `$EndNodes`, …), replace a number by such a
//! token, truncate. Every mutated case goes through [`Case::parse`] and, when it parses and
//! passes the preflight, a small one through [`Model::build`]; every mutated mesh through
//! [`read_msh`]. The property: an `Ok` or an `Err`, never a panic (a panic is reported with
//! the seed's name, the round and the mutated text, written to the temporary folder).
//!
//! Budget: 3000 case files and 3000 meshes, and at most 20 s of wall time per target
//! (whichever comes first; the count reached is printed). The generator's seed is fixed, so a
//! failure reproduces.
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use delam::case::Case;
use delam::case::schema::Geometry;
use delam::mesh::InterfaceKind;
use delam::mesh::gmsh::{GmshBodySpec, read_msh};
use delam::model::Model;

const ROUNDS: usize = 3000;
const BUDGET: Duration = Duration::from_secs(20);

/// xorshift64* (Vigna 2016): small, fast, and the same sequence on every machine.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

const TOKENS: &[&str] = &[
    "nan",
    "inf",
    "-inf",
    "-1",
    "0",
    "1e308",
    "-1e308",
    "1e-320",
    "18446744073709551616",
    "4500000000",
    "\"",
    "'",
    "=",
    "[",
    "]",
    "{",
    "}",
    ",",
    "\n",
    "\n[[loads]]\n",
    "\n[driver]\n",
    "[0_1000000000]",
    "$EndNodes",
    "$Nodes",
    "$Elements",
    "$EndElements",
    "$MeshFormat\n4.1 0 8\n$EndMeshFormat",
    "é",
    "\u{0}",
];

fn mutate(seed: &[u8], rng: &mut Rng) -> Vec<u8> {
    let mut s = seed.to_vec();
    for _ in 0..1 + rng.below(4) {
        let n = s.len().max(1);
        match rng.below(7) {
            0 if !s.is_empty() => {
                let i = rng.below(n);
                s[i] ^= 1 << rng.below(8);
            }
            1 if !s.is_empty() => {
                let i = rng.below(n);
                let j = (i + 1 + rng.below(40)).min(s.len());
                s.drain(i..j);
            }
            2 if !s.is_empty() => {
                let i = rng.below(n);
                let j = (i + 1 + rng.below(200)).min(s.len());
                let span = s[i..j].to_vec();
                let at = rng.below(s.len() + 1);
                s.splice(at..at, span);
            }
            3 => {
                let t = TOKENS[rng.below(TOKENS.len())].as_bytes();
                let at = rng.below(s.len() + 1);
                s.splice(at..at, t.iter().copied());
            }
            4 => {
                // Replace the k-th number by a token.
                let starts: Vec<usize> = (0..s.len())
                    .filter(|&i| {
                        s[i].is_ascii_digit() && (i == 0 || !s[i - 1].is_ascii_alphanumeric())
                    })
                    .collect();
                if let Some(&i) = starts.get(rng.below(starts.len())) {
                    let mut j = i;
                    while j < s.len() && (s[j].is_ascii_digit() || b".eE+-".contains(&s[j])) {
                        j += 1;
                    }
                    let t = TOKENS[rng.below(9)].as_bytes();
                    s.splice(i..j, t.iter().copied());
                }
            }
            5 => {
                let at = rng.below(s.len() + 1);
                s.truncate(at);
            }
            _ => {
                // Swap two lines.
                let text = String::from_utf8_lossy(&s).into_owned();
                let mut lines: Vec<&str> = text.lines().collect();
                if lines.len() > 1 {
                    let (a, b) = (rng.below(lines.len()), rng.below(lines.len()));
                    lines.swap(a, b);
                }
                s = lines.join("\n").into_bytes();
            }
        }
    }
    s
}

fn files(dir: &Path, ext: &str, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            files(&p, ext, out);
        } else if p.extension().is_some_and(|e| e == ext) {
            out.push(p);
        }
    }
}

fn scratch(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("delam-fuzz-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Run `f`, turning a panic into a failure that names the input (written beside).
fn no_panic(dir: &Path, what: &str, round: usize, input: &[u8], f: impl FnOnce()) {
    if catch_unwind(AssertUnwindSafe(f)).is_err() {
        let keep = dir.join(format!("panic-{round}"));
        std::fs::write(&keep, input).unwrap();
        panic!(
            "{what}, round {round}: a panic on the mutated input written to {}",
            keep.display()
        );
    }
}

#[test]
fn mutated_case_files_never_panic() {
    let mut seeds = Vec::new();
    files(Path::new("cases"), "toml", &mut seeds);
    assert!(seeds.len() >= 10, "{} shipped cases", seeds.len());
    let texts: Vec<(PathBuf, Vec<u8>)> = seeds
        .into_iter()
        .map(|p| {
            let t = std::fs::read(&p).unwrap();
            (p, t)
        })
        .collect();
    let dir = scratch("case");
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let start = Instant::now();
    let (mut parsed, mut built, mut rounds) = (0, 0, 0);
    for round in 0..ROUNDS {
        if start.elapsed() > BUDGET {
            break;
        }
        rounds += 1;
        let (path, seed) = &texts[rng.below(texts.len())];
        let input = mutate(seed, &mut rng);
        let text = String::from_utf8_lossy(&input).into_owned();
        // Parse as if from the seed's folder (relative .msh paths resolve as shipped).
        no_panic(&dir, &path.display().to_string(), round, &input, || {
            let Ok(mut case) = Case::parse(&text, path) else {
                return;
            };
            parsed += 1;
            case.limits.allow_large = false;
            if delam::model::preflight::check_case(&case).is_err() {
                return;
            }
            // Build only small models (a few per cent of the rounds) to keep the test fast.
            let small = !matches!(case.file.geometry, Geometry::Gmsh { .. }) || round % 5 == 0;
            if small && round % 10 == 0 && Model::build(&case).is_ok() {
                built += 1;
            }
        });
    }
    eprintln!(
        "case fuzz: {rounds} mutated case files in {:.1} s, {parsed} parsed, {built} models built",
        start.elapsed().as_secs_f64()
    );
    // The budget must allow a meaningful number of rounds, and the mutations must leave
    // some inputs valid (else the fuzz only exercises the first error).
    assert!(rounds >= 500, "{rounds} rounds");
    assert!(parsed > 0 && parsed < rounds, "{parsed} of {rounds} parsed");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn mutated_msh_files_never_panic() {
    let mut seeds = Vec::new();
    files(Path::new("tests/data/gmsh"), "msh", &mut seeds);
    assert!(seeds.len() >= 5);
    let texts: Vec<Vec<u8>> = seeds.iter().map(|p| std::fs::read(p).unwrap()).collect();
    // The bodies of the shipped quarter bend and of the two-ply test meshes.
    let case = Case::load(Path::new("cases/gmsh/quarter-bend.toml")).unwrap();
    let Geometry::Gmsh { bodies, .. } = &case.file.geometry else {
        panic!("a gmsh case");
    };
    let two: Vec<GmshBodySpec> = ["lower", "upper"]
        .iter()
        .map(|p| GmshBodySpec {
            physical: (*p).into(),
            ..bodies[0].clone()
        })
        .collect();
    let specs = [bodies.clone(), two];
    let dir = scratch("msh");
    let file = dir.join("fuzz.msh");
    let mut rng = Rng(0xD1B5_4A32_D192_ED03);
    let start = Instant::now();
    let (mut read, mut rounds) = (0, 0);
    for round in 0..ROUNDS {
        if start.elapsed() > BUDGET {
            break;
        }
        rounds += 1;
        let k = rng.below(texts.len());
        let input = mutate(&texts[k], &mut rng);
        std::fs::write(&file, &input).unwrap();
        let spec = &specs[rng.below(2)];
        no_panic(&dir, &seeds[k].display().to_string(), round, &input, || {
            for kind in [InterfaceKind::Cohesive, InterfaceKind::Tied] {
                if read_msh(&file, spec, kind).is_ok() {
                    read += 1;
                }
            }
        });
    }
    eprintln!(
        "msh fuzz: {rounds} mutated meshes in {:.1} s, {read} read",
        start.elapsed().as_secs_f64()
    );
    assert!(rounds >= 500, "{rounds} rounds");
    assert!(
        read > 0,
        "no mutated mesh was read: the mutations are too destructive"
    );
    std::fs::remove_dir_all(&dir).ok();
}
