//! The `.msh` 4.1 ASCII reader: the file as Gmsh wrote it, with Gmsh's tags ([`MshFile`]).
//!
//! Reads sections `$MeshFormat`, `$PhysicalNames`, `$Entities`, `$Nodes` and `$Elements`,
//! skips the others (`$Periodic`, `$NodeData`, ...) and rejects partitioned meshes. Every
//! error names the file, the section and the line.

use std::collections::HashMap;
use std::path::Path;

use crate::{Error, Result};

/// One non-empty line: its 1-based number and its whitespace-separated tokens.
struct Record<'a> {
    line: usize,
    tokens: Vec<&'a str>,
    text: &'a str,
}

/// The records of one section, read in order.
struct Cursor<'a, 'b> {
    path: &'b Path,
    section: &'b str,
    header_line: usize,
    records: &'b [Record<'a>],
    next: usize,
}

impl<'a, 'b> Cursor<'a, 'b> {
    fn new(path: &'b Path, section: &'b Section<'a>) -> Self {
        Self {
            path,
            section: section.name,
            header_line: section.line,
            records: &section.records,
            next: 0,
        }
    }

    fn field(&self, line: usize) -> String {
        format!("{}: ${}, line {line}", self.path.display(), self.section)
    }

    /// The next record, with at least `min_tokens` tokens.
    fn record(&mut self, min_tokens: usize, what: &str) -> Result<&'b Record<'a>> {
        let Some(r) = self.records.get(self.next) else {
            return Err(Error::invalid(
                format!(
                    "{}: ${} (from line {})",
                    self.path.display(),
                    self.section,
                    self.header_line
                ),
                "end of section",
                format!("{what}: the section is cut short"),
            ));
        };
        self.next += 1;
        if r.tokens.len() < min_tokens {
            return Err(Error::invalid(
                self.field(r.line),
                r.text.trim(),
                format!("{what} ({min_tokens} values at least)"),
            ));
        }
        Ok(r)
    }

    /// Refuse a count `n` of records a header claims when fewer than `n × per_item` records
    /// remain in the section (before anything of that size is allocated).
    fn claim(&self, r: &Record<'a>, n: usize, per_item: usize, what: &str) -> Result<()> {
        let left = self.records.len() - self.next;
        if n.checked_mul(per_item).is_none_or(|need| need > left) {
            return Err(Error::invalid(
                self.field(r.line),
                n,
                format!(
                    "{what} that the section holds: it has only {left} more lines, too few \
                     for {n} (the counts disagree with the data)"
                ),
            ));
        }
        Ok(())
    }

    /// Token `i` of record `r` as a number.
    fn number<T: std::str::FromStr>(&self, r: &Record<'a>, i: usize, what: &str) -> Result<T> {
        let token = r.tokens.get(i).copied().unwrap_or("");
        token
            .parse()
            .map_err(|_| Error::invalid(self.field(r.line), token, format!("{what} (a number)")))
    }
}

/// A `$Name` … `$EndName` section.
struct Section<'a> {
    name: &'a str,
    /// Line of `$Name`.
    line: usize,
    records: Vec<Record<'a>>,
}

/// A block of elements of one type on one entity.
pub(super) struct ElementBlock {
    pub(super) entity_dim: i32,
    pub(super) entity_tag: i32,
    pub(super) element_type: i32,
    /// Line of the block header.
    pub(super) line: usize,
    /// (element tag, node tags); no node tags for the types delam does not read.
    pub(super) elements: Vec<(usize, Vec<usize>)>,
}

/// The parts of a `.msh` file that delam uses, with Gmsh's numbering.
pub(super) struct MshFile {
    /// (dimension, tag) → name.
    pub(super) physical_names: HashMap<(i32, i32), String>,
    /// (dimension, entity tag) → physical tags.
    pub(super) entity_physicals: HashMap<(i32, i32), Vec<i32>>,
    /// Node tag → coordinates.
    pub(super) nodes: HashMap<usize, [f64; 3]>,
    pub(super) blocks: Vec<ElementBlock>,
}

/// Nodes per element of the Gmsh types delam reads.
fn nodes_per_element(element_type: i32) -> Option<usize> {
    match element_type {
        1 => Some(2),
        3 => Some(4),
        8 => Some(3),
        10 => Some(9),
        15 => Some(1),
        _ => None,
    }
}

/// A readable name of a Gmsh element type, for error messages.
pub(super) fn element_type_name(element_type: i32) -> &'static str {
    match element_type {
        1 => "2-node line",
        2 => "3-node triangle",
        3 => "4-node quadrangle",
        4 => "4-node tetrahedron",
        5 => "8-node hexahedron",
        6 => "6-node prism",
        7 => "5-node pyramid",
        8 => "3-node line",
        9 => "6-node triangle",
        10 => "9-node quadrangle",
        15 => "1-node point",
        16 => "8-node quadrangle",
        20 => "9-node triangle",
        21 => "10-node triangle",
        26 => "4-node line",
        36 => "16-node quadrangle",
        _ => "unsupported element",
    }
}

impl MshFile {
    pub(super) fn parse(path: &Path, text: &str) -> Result<Self> {
        check_format(path, text)?;
        let sections = split_sections(path, text)?;
        let mut file = MshFile {
            physical_names: HashMap::new(),
            entity_physicals: HashMap::new(),
            nodes: HashMap::new(),
            blocks: Vec::new(),
        };
        let (mut has_entities, mut has_nodes, mut has_elements) = (false, false, false);
        for s in &sections {
            match s.name {
                "PhysicalNames" => file.parse_physical_names(path, s)?,
                "Entities" => {
                    has_entities = true;
                    file.parse_entities(path, s)?;
                }
                "Nodes" => {
                    has_nodes = true;
                    file.parse_nodes(path, s)?;
                }
                "Elements" => {
                    has_elements = true;
                    file.parse_elements(path, s)?;
                }
                "PartitionedEntities" => {
                    return Err(Error::invalid(
                        format!("{}: line {}", path.display(), s.line),
                        "$PartitionedEntities",
                        "an unpartitioned mesh (do not partition it in Gmsh)",
                    ));
                }
                _ => {}
            }
        }
        for (present, name) in [
            (has_entities, "$Entities"),
            (has_nodes, "$Nodes"),
            (has_elements, "$Elements"),
        ] {
            if !present {
                return Err(Error::invalid(
                    format!("{}: sections", path.display()),
                    format!("no {name}"),
                    "the sections $Entities, $Nodes and $Elements of a 4.1 file with physical groups",
                ));
            }
        }
        Ok(file)
    }

    fn parse_physical_names(&mut self, path: &Path, s: &Section<'_>) -> Result<()> {
        let mut c = Cursor::new(path, s);
        let head = c.record(1, "number of physical names")?;
        let n: usize = c.number(head, 0, "number of physical names")?;
        for _ in 0..n {
            let r = c.record(3, "physical name: dimension, tag, \"name\"")?;
            let dim: i32 = c.number(r, 0, "dimension of the physical group")?;
            let tag: i32 = c.number(r, 1, "tag of the physical group")?;
            let name = match (r.text.find('"'), r.text.rfind('"')) {
                (Some(a), Some(b)) if b > a => &r.text[a + 1..b],
                _ => {
                    let field = c.field(r.line);
                    return Err(Error::invalid(
                        field,
                        r.text.trim(),
                        "a quoted physical name",
                    ));
                }
            };
            self.physical_names.insert((dim, tag), name.to_string());
        }
        Ok(())
    }

    fn parse_entities(&mut self, path: &Path, s: &Section<'_>) -> Result<()> {
        let mut c = Cursor::new(path, s);
        let head = c.record(4, "numbers of points, curves, surfaces and volumes")?;
        let mut counts = [0usize; 4];
        for (d, count) in counts.iter_mut().enumerate() {
            *count = c.number(head, d, "number of entities")?;
        }
        for (dim, &count) in counts.iter().enumerate() {
            // A point: tag x y z n phys…; others: tag 6 box coordinates n phys… bounding….
            let at = if dim == 0 { 4 } else { 7 };
            for _ in 0..count {
                let r = c.record(at + 1, "entity: tag, coordinates, number of physical tags")?;
                let tag: i32 = c.number(r, 0, "entity tag")?;
                let n: usize = c.number(r, at, "number of physical tags")?;
                if n > r.tokens.len() {
                    return Err(Error::invalid(
                        c.field(r.line),
                        n,
                        format!(
                            "a number of physical tags the line holds ({} values)",
                            r.tokens.len()
                        ),
                    ));
                }
                let mut tags = Vec::with_capacity(n);
                for k in 0..n {
                    tags.push(c.number(r, at + 1 + k, "physical tag")?);
                }
                self.entity_physicals.insert((dim as i32, tag), tags);
            }
        }
        Ok(())
    }

    fn parse_nodes(&mut self, path: &Path, s: &Section<'_>) -> Result<()> {
        let mut c = Cursor::new(path, s);
        let head = c.record(4, "numEntityBlocks numNodes minNodeTag maxNodeTag")?;
        let blocks: usize = c.number(head, 0, "number of node blocks")?;
        let total: usize = c.number(head, 1, "number of nodes")?;
        c.claim(head, blocks, 1, "a number of node blocks")?;
        c.claim(head, total, 2, "a number of nodes")?;
        let mut read = 0usize;
        for _ in 0..blocks {
            let h = c.record(
                4,
                "node block: entityDim entityTag parametric numNodesInBlock",
            )?;
            let dim: usize = c.number(h, 0, "entity dimension")?;
            let parametric: u8 = c.number(h, 2, "parametric flag")?;
            let n: usize = c.number(h, 3, "number of nodes in the block")?;
            c.claim(h, n, 2, "a number of nodes in the block")?;
            read += n;
            let mut tags = Vec::with_capacity(n);
            for _ in 0..n {
                let r = c.record(1, "node tag")?;
                tags.push((c.number::<usize>(r, 0, "node tag")?, r.line));
            }
            let width = 3 + if parametric == 1 { dim } else { 0 };
            for (tag, line) in tags {
                let r = c.record(width, "node coordinates x y z")?;
                let mut x = [0.0f64; 3];
                for (k, v) in x.iter_mut().enumerate() {
                    *v = c.number(r, k, "node coordinate")?;
                    if !v.is_finite() {
                        return Err(Error::invalid(
                            c.field(r.line),
                            r.tokens[k],
                            format!("finite coordinates of node {tag} (mm)"),
                        ));
                    }
                }
                if self.nodes.insert(tag, x).is_some() {
                    return Err(Error::invalid(c.field(line), tag, "node tags used once"));
                }
            }
        }
        if read != total {
            return Err(Error::invalid(
                c.field(head.line),
                total,
                format!("the number of nodes the blocks hold ({read})"),
            ));
        }
        Ok(())
    }

    fn parse_elements(&mut self, path: &Path, s: &Section<'_>) -> Result<()> {
        let mut c = Cursor::new(path, s);
        let head = c.record(4, "numEntityBlocks numElements minElementTag maxElementTag")?;
        let blocks: usize = c.number(head, 0, "number of element blocks")?;
        let total: usize = c.number(head, 1, "number of elements")?;
        c.claim(head, blocks, 1, "a number of element blocks")?;
        c.claim(head, total, 1, "a number of elements")?;
        let mut read = 0usize;
        for _ in 0..blocks {
            let h = c.record(
                4,
                "element block: entityDim entityTag elementType numElementsInBlock",
            )?;
            let mut block = ElementBlock {
                entity_dim: c.number(h, 0, "entity dimension")?,
                entity_tag: c.number(h, 1, "entity tag")?,
                element_type: c.number(h, 2, "element type")?,
                line: h.line,
                elements: Vec::new(),
            };
            let n: usize = c.number(h, 3, "number of elements in the block")?;
            c.claim(h, n, 1, "a number of elements in the block")?;
            read += n;
            let expected = nodes_per_element(block.element_type);
            for _ in 0..n {
                let r = c.record(2, "element: tag and node tags")?;
                if let Some(m) = expected {
                    if r.tokens.len() != m + 1 {
                        return Err(Error::invalid(
                            c.field(r.line),
                            r.text.trim(),
                            format!(
                                "an element tag and {m} node tags ({})",
                                element_type_name(block.element_type)
                            ),
                        ));
                    }
                    let tag = c.number(r, 0, "element tag")?;
                    let mut nodes = Vec::with_capacity(m);
                    for k in 1..=m {
                        nodes.push(c.number(r, k, "node tag")?);
                    }
                    block.elements.push((tag, nodes));
                } else {
                    block
                        .elements
                        .push((c.number(r, 0, "element tag")?, Vec::new()));
                }
            }
            self.blocks.push(block);
        }
        if read != total {
            return Err(Error::invalid(
                c.field(head.line),
                total,
                format!("the number of elements the blocks hold ({read})"),
            ));
        }
        Ok(())
    }
}

/// Require `$MeshFormat` first, with version 4.1 and file-type 0 (ASCII). Done on the raw lines
/// before anything else, since the rest of a binary file is not text.
fn check_format(path: &Path, text: &str) -> Result<()> {
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let field = format!("{}: $MeshFormat", path.display());
    match lines.next() {
        Some((_, l)) if l.trim() == "$MeshFormat" => {}
        first => {
            return Err(Error::invalid(
                format!(
                    "{}: line {}",
                    path.display(),
                    first.map_or(1, |(i, _)| i + 1)
                ),
                first.map_or("", |(_, l)| l.trim()),
                "a Gmsh .msh file starting with $MeshFormat",
            ));
        }
    }
    let Some((_, l)) = lines.next() else {
        return Err(Error::invalid(
            field,
            "end of file",
            "version-number file-type data-size",
        ));
    };
    let t: Vec<&str> = l.split_whitespace().collect();
    if t.len() < 3 {
        return Err(Error::invalid(
            field,
            l.trim(),
            "version-number file-type data-size, e.g. 4.1 0 8",
        ));
    }
    if t[0] != "4.1" {
        return Err(Error::invalid(
            field,
            format!("version {}", t[0]),
            "MSH version 4.1 (in Gmsh: Mesh.MshFileVersion = 4.1;)",
        ));
    }
    if t[1] != "0" {
        return Err(Error::invalid(
            field,
            format!("file-type {} (binary)", t[1]),
            "an ASCII file, file-type 0 (in Gmsh: Mesh.Binary = 0;)",
        ));
    }
    Ok(())
}

/// Split the text into sections of non-empty records.
fn split_sections<'a>(path: &Path, text: &'a str) -> Result<Vec<Section<'a>>> {
    let mut sections = Vec::new();
    let mut open: Option<Section<'a>> = None;
    for (i, l) in text.lines().enumerate() {
        let t = l.trim();
        if t.is_empty() {
            continue;
        }
        if let Some(name) = t.strip_prefix("$End") {
            match open.take() {
                Some(s) if s.name == name => sections.push(s),
                _ => {
                    return Err(Error::invalid(
                        format!("{}: line {}", path.display(), i + 1),
                        t,
                        "a section end matching the open section",
                    ));
                }
            }
        } else if let Some(name) = t.strip_prefix('$').filter(|_| open.is_none()) {
            open = Some(Section {
                name,
                line: i + 1,
                records: Vec::new(),
            });
        } else if let Some(s) = open.as_mut() {
            s.records.push(Record {
                line: i + 1,
                tokens: t.split_whitespace().collect(),
                text: l,
            });
        } else {
            return Err(Error::invalid(
                format!("{}: line {}", path.display(), i + 1),
                t,
                "text inside a $Section … $EndSection",
            ));
        }
    }
    if let Some(s) = open {
        return Err(Error::invalid(
            format!("{}: line {}", path.display(), s.line),
            format!("${}", s.name),
            format!("a section closed by $End{}", s.name),
        ));
    }
    Ok(sections)
}
