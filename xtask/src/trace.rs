//! `cargo xtask trace [--check]`: the traceability matrix, docs/TRACEABILITY.md,
//! read from the code.
//!
//! - **Sources.** Every public function (`pub fn`, free, inherent method, or
//!   method of a public trait) in the library crates carries one tag in its
//!   doc comment, `[ref: PART; PART …]`, where a PART is a paper's short id
//!   and a place in it (`seed000 eq. (11)`, `seed003 Table 5-1`); `beyond`
//!   for a capability the papers do not have (intermittent faults, shards,
//!   Monte Carlo validation …); or `support` for what implements no formula
//!   (accessors, validation, file formats, numerical kernels such as erfc).
//! - **Tests.** A test verifies a function when it can reach it (it is in
//!   the function's crate, or names that crate or the `fdcert` facade) and
//!   its body, or a helper of its file it calls, names the function (a method whose name another public
//!   function shares: the method and its type, where the type may also be
//!   that of a value the test gets from a function it names).
//!   Tests are `#[test]` functions, the functions of `proptest!` blocks, and
//!   the doc examples of every item.  This is a match by name: it can credit
//!   a test that calls another function of the same name, and it misses a
//!   shared method name called on a value whose type the test never writes.  The binary's entry point,
//!   [`CLI_MAIN`], is verified by the tests that run the binary.
//! - **Reproduction items.** An item of `cargo xtask reproduce` runs a
//!   function when the item's function, or an xtask function it calls, names
//!   it, in the same way.
//!
//! `--check` fails, listing each problem, when a public function has no tag
//! or a malformed one, a traced place in a paper has neither a test nor a
//! reproduction item, a `beyond` function has no test, a `support` function
//! has neither a test nor a reproduction item, or
//! docs/TRACEABILITY.md is not what the code gives.

use fdcert::papers::Paper;
use proc_macro2::{Delimiter, TokenStream, TokenTree};
use quote::ToTokens;
use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use syn::{Attribute, ImplItem, Item, TraitItem, Visibility};

/// The crates whose public functions are traced, by directory under crates/.
const CRATES: [&str; 8] = ["gauss", "linsys", "faultchain", "parity", "detect", "reliability", "certify", "fdcert"];

/// The part of a tag that marks a capability beyond the papers.
const BEYOND: &str = "beyond";

/// The part of a tag that marks a function that implements no formula.
const SUPPORT: &str = "support";

/// The command line's entry point, which the tests that run the binary
/// (`env!("CARGO_BIN_EXE_fdcert")`) verify without naming it.
const CLI_MAIN: &str = "fdcert::cli::main";

/// How many tests a row names before it counts the rest.
const TESTS_SHOWN: usize = 4;

/// One public function and its tag.
struct PublicFn {
    /// Its crate (`fdcert_parity`).
    krate: String,
    /// `fdcert_faultchain::analyze` or `fdcert_linsys::StateSpace::new`.
    display: String,
    /// The type or trait a method belongs to.
    owner: Option<String>,
    name: String,
    /// `crates/faultchain/src/analyze.rs:120`.
    location: String,
    /// The first sentence of the doc comment.
    summary: String,
    /// The tag's parts, or why there is none.
    refs: Result<Vec<Ref>, String>,
    /// The identifiers of its return type (`Self` written as its type).
    returns: BTreeSet<String>,
}

/// One part of a tag.
#[derive(Clone, PartialEq, Eq, PartialOrd, Ord)]
enum Ref {
    /// A paper's short id and a place in it.
    Paper {
        id: String,
        place: String,
    },
    Beyond,
    Support,
}

/// A test, by file and name, with every identifier it names.
struct Test {
    name: String,
    idents: BTreeSet<String>,
    /// The crate whose tests or docs hold it (`fdcert_parity`).
    krate: String,
}

/// `cargo xtask trace [--check]`.
pub fn main(root: &Path, args: &[String]) -> ExitCode {
    let check = match args {
        [] => false,
        [a] if a == "--check" => true,
        _ => {
            eprintln!("usage: cargo xtask trace [--check]");
            return ExitCode::from(2);
        }
    };
    let matrix = match Matrix::read(root) {
        Ok(m) => m,
        Err(e) => {
            eprintln!("trace: {e}");
            return ExitCode::from(1);
        }
    };
    let text = matrix.markdown();
    let path = root.join("docs").join("TRACEABILITY.md");
    let mut problems = matrix.problems();
    if check {
        if std::fs::read_to_string(&path).ok().as_deref() != Some(text.as_str()) {
            problems.push("docs/TRACEABILITY.md is not what the code gives: run `cargo xtask trace`".into());
        }
    } else if let Err(e) = std::fs::write(&path, &text) {
        eprintln!("trace: cannot write {}: {e}", path.display());
        return ExitCode::from(1);
    }
    for p in &problems {
        eprintln!("trace: {p}");
    }
    println!(
        "trace: {} public functions, {} tests, {} problems{}",
        matrix.functions.len(),
        matrix.tests.len(),
        problems.len(),
        if check { "" } else { "; wrote docs/TRACEABILITY.md" }
    );
    if problems.is_empty() { ExitCode::SUCCESS } else { ExitCode::from(1) }
}

/// Everything the matrix is made of.
struct Matrix {
    functions: Vec<PublicFn>,
    /// Public constants and statics: name → the identifiers of their type.
    values: BTreeMap<String, BTreeSet<String>>,
    tests: Vec<Test>,
    /// Reproduction item name → every identifier its run names.
    items: Vec<(String, BTreeSet<String>)>,
}

impl Matrix {
    fn read(root: &Path) -> Result<Matrix, String> {
        let mut functions = Vec::new();
        let mut values = BTreeMap::new();
        let mut tests = Vec::new();
        for krate in CRATES {
            let dir = root.join("crates").join(krate);
            let crate_name = if krate == "fdcert" { "fdcert".to_string() } else { format!("fdcert_{krate}") };
            let first_test = tests.len();
            for file in rust_files(&dir.join("src"))? {
                if file.starts_with(dir.join("src").join("bin")) {
                    continue;
                }
                let ast = parse(&file)?;
                let rel = relative(root, &file);
                let module = module_path(&crate_name, &dir.join("src"), &file);
                public_fns(&ast.items, &crate_name, &module, &rel, &mut functions);
                public_values(&ast.items, &mut values);
                doc_examples(&ast.attrs, &ast.items, &rel, &mut tests);
                unit_tests(&ast.items, &rel, &mut tests);
            }
            for file in rust_files(&dir.join("tests"))? {
                let ast = parse(&file)?;
                file_tests(&ast.items, &relative(root, &file), &mut tests);
            }
            tests[first_test..].iter_mut().for_each(|t| t.krate = crate_name.clone());
        }
        let mut items = reproduction_items(&root.join("xtask").join("src"))?;
        let mut matrix = Matrix { functions, values, tests: Vec::new(), items: Vec::new() };
        // A value a test gets from a function it names has that function's
        // return type: `exact_sum(…).p_system()` names `ExactTerms::p_system`.
        tests.iter_mut().for_each(|t| matrix.add_returned_types(&mut t.idents));
        items.iter_mut().for_each(|(_, ids)| matrix.add_returned_types(ids));
        (matrix.tests, matrix.items) = (tests, items);
        Ok(matrix)
    }

    /// Adds the return types of every function the set names, and the types
    /// of the public constants it names, until nothing changes.
    fn add_returned_types(&self, idents: &mut BTreeSet<String>) {
        loop {
            let before = idents.len();
            let mut types: Vec<String> = self
                .functions
                .iter()
                .filter(|f| self.names(idents, f))
                .flat_map(|f| f.returns.iter().cloned())
                .collect();
            types.extend(self.values.iter().filter(|(v, _)| idents.contains(*v)).flat_map(|(_, t)| t.iter().cloned()));
            idents.extend(types);
            if idents.len() == before {
                return;
            }
        }
    }

    /// The tests that name `f` and can reach it: tests of its crate, or
    /// tests that name its crate or the facade.
    fn tests_of(&self, f: &PublicFn) -> Vec<&str> {
        self.tests
            .iter()
            .filter(|t| t.krate == f.krate || t.idents.contains(&f.krate) || t.idents.contains("fdcert"))
            .filter(|t| self.names(&t.idents, f))
            .map(|t| t.name.as_str())
            .collect()
    }

    /// The reproduction items that run `f`.
    fn items_of(&self, f: &PublicFn) -> Vec<&str> {
        self.items.iter().filter(|(_, ids)| self.names(ids, f)).map(|(n, _)| n.as_str()).collect()
    }

    /// Whether a set of identifiers names `f`: by its name, and a method whose
    /// name another public function shares, with its type too.
    fn names(&self, idents: &BTreeSet<String>, f: &PublicFn) -> bool {
        if f.display == CLI_MAIN {
            return idents.contains("CARGO_BIN_EXE_fdcert");
        }
        let shared = || self.functions.iter().filter(|g| g.name == f.name).nth(1).is_some();
        idents.contains(&f.name) && f.owner.as_ref().is_none_or(|o| idents.contains(o) || !shared())
    }

    fn problems(&self) -> Vec<String> {
        let mut out = Vec::new();
        for f in &self.functions {
            match &f.refs {
                Err(why) => out.push(format!("{} ({}): {why}", f.display, f.location)),
                Ok(refs) if refs.contains(&Ref::Beyond) && self.tests_of(f).is_empty() => {
                    out.push(format!("{} ({}) goes beyond the papers and no test names it", f.display, f.location))
                }
                Ok(refs)
                    if refs.contains(&Ref::Support) && self.tests_of(f).is_empty() && self.items_of(f).is_empty() =>
                {
                    out.push(format!(
                        "{} ({}) is support and no test or reproduction item names it",
                        f.display, f.location
                    ))
                }
                Ok(_) => {}
            }
        }
        for ((id, place), fns) in self.places() {
            if fns.iter().all(|f| self.tests_of(f).is_empty() && self.items_of(f).is_empty()) {
                out.push(format!("{id} {} has no test and no reproduction item", place.0));
            }
        }
        out
    }

    /// (paper id, place) → the functions that implement it, in paper order.
    fn places(&self) -> BTreeMap<(String, PlaceKey), Vec<&PublicFn>> {
        let mut map: BTreeMap<(String, PlaceKey), Vec<&PublicFn>> = BTreeMap::new();
        for f in &self.functions {
            for r in f.refs.iter().flatten() {
                if let Ref::Paper { id, place } = r {
                    map.entry((id.clone(), PlaceKey(place.clone()))).or_default().push(f);
                }
            }
        }
        map
    }

    fn markdown(&self) -> String {
        let mut s = String::new();
        let tagged = |kind: Ref| -> Vec<&PublicFn> {
            self.functions.iter().filter(|f| f.refs.as_ref().is_ok_and(|r| r.contains(&kind))).collect()
        };
        let (beyond, support) = (tagged(Ref::Beyond), tagged(Ref::Support));
        let places = self.places();
        let _ = writeln!(
            s,
            "# Traceability\n\n\
             Written by `cargo xtask trace` from the code; do not edit. `cargo xtask trace --check`, in CI, \
             fails when a public function has no source tag, a traced place in a paper has neither a test \
             nor a reproduction item, a function beyond the papers has no test, a support function has \
             neither a test nor a reproduction item, or this file is stale.\n\n\
             - **Source**: the tag `[ref: …]` in the function's doc comment names the paper (by the short id \
             of [papers.md](papers.md)) and the equation, table, figure or section it implements; \
             `beyond` marks a capability the papers do not have; `support` marks what implements no \
             formula (accessors, validation, file formats, numerical kernels such as erfc).\n\
             - **Verified by**: the tests that can reach the function (in its crate, or naming that crate \
             or the `fdcert` facade) and name it, in their body or a helper of their \
             file (a method whose name another public function shares: the method and its type, or a \
             function the test names that returns the type); `doc:` \
             marks a doc example. This is a match by name: it can credit a test that calls another \
             function of the same name, and it misses a shared method name called on a value whose type \
             the test never writes. The first {TESTS_SHOWN} are shown, then how many more.\n\
             - **Reproduced by**: the items of `cargo xtask reproduce` whose run names the function \
             ([REPRODUCTION.md](REPRODUCTION.md) has their verdicts).\n\n\
             {} public functions: {} implement {} places in the papers, {} go beyond them, {} support them \
             (a function may be in more than one group); {} tests.\n",
            self.functions.len(),
            self.functions.iter().filter(|f| f.refs.iter().flatten().any(|r| matches!(r, Ref::Paper { .. }))).count(),
            places.len(),
            beyond.len(),
            support.len(),
            self.tests.len()
        );
        for paper in fdcert::papers::ALL {
            self.paper_section(&mut s, &paper, &places);
        }
        for (title, fns) in [("Beyond the papers", &beyond), ("Support", &support)] {
            let _ = writeln!(
                s,
                "## {title}\n\n| function | what it does | verified by | reproduced by |\n|---|---|---|---|"
            );
            for f in fns.iter() {
                let _ = writeln!(
                    s,
                    "| {} | {} | {} | {} |",
                    function_cell(f),
                    f.summary,
                    tests_cell(&self.tests_of(f)),
                    items_cell(&self.items_of(f))
                );
            }
            s.push('\n');
        }
        s.truncate(s.trim_end().len());
        s.push('\n');
        s
    }

    fn paper_section(&self, s: &mut String, paper: &Paper, places: &BTreeMap<(String, PlaceKey), Vec<&PublicFn>>) {
        let _ = writeln!(
            s,
            "## {} (`{}`)\n\n{}.\n\n| where in the paper | implemented by | verified by | reproduced by |\n|---|---|---|---|",
            paper.short,
            paper.id,
            paper.citation()
        );
        for ((id, place), fns) in places {
            if id != paper.id {
                continue;
            }
            for (i, f) in fns.iter().enumerate() {
                let where_ = if i == 0 { place.0.as_str() } else { "" };
                let _ = writeln!(
                    s,
                    "| {where_} | {} | {} | {} |",
                    function_cell(f),
                    tests_cell(&self.tests_of(f)),
                    items_cell(&self.items_of(f))
                );
            }
        }
        s.push('\n');
    }
}

/// A place in a paper, ordered as a reader finds it: by kind, then by its
/// numbers compared as numbers (eq. (9) before eq. (10)).
#[derive(Clone, PartialEq, Eq)]
struct PlaceKey(String);

impl PlaceKey {
    /// (kind, the numbers in order, the text): `eq. (5-36)` is (0, [5, 36], …).
    fn key(&self) -> (usize, Vec<u64>, String) {
        let text = self.0.to_lowercase();
        let kind = ["eq", "def", "theorem", "lemma", "table", "fig", "sec", "app"]
            .iter()
            .position(|k| text.starts_with(k))
            .unwrap_or(9);
        let numbers = text.split(|c: char| !c.is_ascii_digit()).filter_map(|n| n.parse().ok()).collect();
        (kind, numbers, text)
    }
}

impl PartialOrd for PlaceKey {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for PlaceKey {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.key().cmp(&other.key())
    }
}

fn function_cell(f: &PublicFn) -> String {
    // The file without the line, so that an edit elsewhere in it leaves the matrix unchanged.
    let file = f.location.rsplit_once(':').map_or(f.location.as_str(), |(file, _)| file);
    format!("`{}` ({file})", f.display)
}

fn items_cell(items: &[&str]) -> String {
    if items.is_empty() { "—".into() } else { items.join(", ") }
}

fn tests_cell(tests: &[&str]) -> String {
    if tests.is_empty() {
        return "**none**".into();
    }
    let mut cell = tests.iter().take(TESTS_SHOWN).map(|t| format!("`{t}`")).collect::<Vec<_>>().join(", ");
    if tests.len() > TESTS_SHOWN {
        let _ = write!(cell, " and {} more", tests.len() - TESTS_SHOWN);
    }
    cell
}

fn rust_files(dir: &Path) -> Result<Vec<PathBuf>, String> {
    let mut out = Vec::new();
    if !dir.exists() {
        return Ok(out);
    }
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let entries = std::fs::read_dir(&d).map_err(|e| format!("cannot read {}: {e}", d.display()))?;
        for entry in entries {
            let path = entry.map_err(|e| format!("cannot read {}: {e}", d.display()))?.path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|x| x == "rs") {
                out.push(path);
            }
        }
    }
    out.sort();
    Ok(out)
}

fn parse(path: &Path) -> Result<syn::File, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    syn::parse_file(&text).map_err(|e| format!("cannot parse {}: {e}", path.display()))
}

fn relative(root: &Path, path: &Path) -> String {
    path.strip_prefix(root).unwrap_or(path).display().to_string()
}

/// `fdcert_parity::kalman` for crates/parity/src/kalman.rs (lib.rs and mod.rs name their directory).
fn module_path(crate_name: &str, src: &Path, file: &Path) -> String {
    let mut path = vec![crate_name.to_string()];
    if let Ok(rel) = file.strip_prefix(src) {
        for c in rel.with_extension("").components() {
            let c = c.as_os_str().to_string_lossy();
            if c != "lib" && c != "mod" {
                path.push(c.into_owned());
            }
        }
    }
    path.join("::")
}

/// The text of an item's doc comment.
fn doc_text(attrs: &[Attribute]) -> String {
    let mut doc = String::new();
    for a in attrs {
        if let syn::Meta::NameValue(nv) = &a.meta
            && nv.path.is_ident("doc")
            && let syn::Expr::Lit(syn::ExprLit { lit: syn::Lit::Str(s), .. }) = &nv.value
        {
            doc.push_str(&s.value());
            doc.push('\n');
        }
    }
    doc
}

fn is_cfg_test(attrs: &[Attribute]) -> bool {
    attrs.iter().any(|a| a.path().is_ident("cfg") && a.meta.to_token_stream().to_string().contains("test"))
}

/// The tag of a doc comment.
fn parse_refs(doc: &str) -> Result<Vec<Ref>, String> {
    let start = doc.find("[ref: ").ok_or("no [ref: …] tag in its doc comment")?;
    let body = &doc[start + 6..];
    let end = body.find(']').ok_or("its [ref: …] tag is not closed")?;
    if body[end..].contains("[ref: ") {
        return Err("more than one [ref: …] tag (put every part in one, separated by ';')".into());
    }
    let known: Vec<&str> = fdcert::papers::ALL.iter().map(|p| p.id).collect();
    body[..end]
        .split(';')
        .map(|part| {
            let part = part.split_whitespace().collect::<Vec<_>>().join(" ");
            match part.as_str() {
                BEYOND => return Ok(Ref::Beyond),
                SUPPORT => return Ok(Ref::Support),
                _ => {}
            }
            match part.split_once(' ') {
                Some((id, place)) if known.contains(&id) => Ok(Ref::Paper { id: id.into(), place: place.into() }),
                _ => Err(format!(
                    "tag part {part:?} is neither `{BEYOND}`, `{SUPPORT}` nor a paper id ({}) and a place",
                    known.join(", ")
                )),
            }
        })
        .collect()
}

fn first_sentence(doc: &str) -> String {
    let para = doc.split("\n\n").next().unwrap_or("").split_whitespace().collect::<Vec<_>>().join(" ");
    let end = para.find(". ").map_or(para.len(), |i| i + 1);
    para[..end].replace('|', "\\|")
}

fn public_fns(items: &[Item], krate: &str, module: &str, file: &str, out: &mut Vec<PublicFn>) {
    let mut push = |owner: Option<String>, sig: &syn::Signature, attrs: &[Attribute]| {
        let doc = doc_text(attrs);
        let name = sig.ident.to_string();
        let line = sig.ident.span().start().line;
        let mut returns = BTreeSet::new();
        idents_of(sig.output.to_token_stream(), &mut returns);
        if returns.remove("Self")
            && let Some(o) = &owner
        {
            returns.insert(o.clone());
        }
        let display = match &owner {
            Some(o) => format!("{module}::{o}::{name}"),
            None => format!("{module}::{name}"),
        };
        out.push(PublicFn {
            krate: krate.to_string(),
            display,
            owner,
            name,
            location: format!("{file}:{line}"),
            summary: first_sentence(&doc),
            refs: parse_refs(&doc),
            returns,
        });
    };
    let mut nested = Vec::new();
    for item in items {
        match item {
            Item::Fn(f) if matches!(f.vis, Visibility::Public(_)) => push(None, &f.sig, &f.attrs),
            Item::Impl(imp) if imp.trait_.is_none() && !is_cfg_test(&imp.attrs) => {
                let owner = type_name(&imp.self_ty);
                for it in &imp.items {
                    if let ImplItem::Fn(m) = it
                        && matches!(m.vis, Visibility::Public(_))
                    {
                        push(owner.clone(), &m.sig, &m.attrs);
                    }
                }
            }
            Item::Trait(t) if matches!(t.vis, Visibility::Public(_)) => {
                for it in &t.items {
                    if let TraitItem::Fn(m) = it {
                        push(Some(t.ident.to_string()), &m.sig, &m.attrs);
                    }
                }
            }
            Item::Mod(m) if !is_cfg_test(&m.attrs) => {
                if let Some((_, inner)) = &m.content {
                    nested.push((format!("{module}::{}", m.ident), inner));
                }
            }
            _ => {}
        }
    }
    for (module, inner) in nested {
        public_fns(inner, krate, &module, file, out);
    }
}

/// The public constants and statics of a file, with their types' identifiers.
fn public_values(items: &[Item], out: &mut BTreeMap<String, BTreeSet<String>>) {
    for item in items {
        let (vis, ident, ty) = match item {
            Item::Const(c) => (&c.vis, &c.ident, &c.ty),
            Item::Static(s) => (&s.vis, &s.ident, &s.ty),
            _ => continue,
        };
        if matches!(vis, Visibility::Public(_)) {
            idents_of(ty.to_token_stream(), out.entry(ident.to_string()).or_default());
        }
    }
}

fn type_name(ty: &syn::Type) -> Option<String> {
    match ty {
        syn::Type::Path(p) => p.path.segments.last().map(|s| s.ident.to_string()),
        _ => None,
    }
}

/// Every identifier in a token stream, macro bodies included (and the
/// binary's name where `env!` gives its path).
fn idents_of(tokens: TokenStream, out: &mut BTreeSet<String>) {
    for t in tokens {
        match t {
            TokenTree::Ident(i) => {
                out.insert(i.to_string());
            }
            TokenTree::Group(g) => idents_of(g.stream(), out),
            TokenTree::Literal(l) if l.to_string() == "\"CARGO_BIN_EXE_fdcert\"" => {
                out.insert("CARGO_BIN_EXE_fdcert".into());
            }
            _ => {}
        }
    }
}

/// Every identifier-like word of a text (a doc example).
fn words_of(text: &str) -> BTreeSet<String> {
    text.split(|c: char| !(c.is_alphanumeric() || c == '_')).filter(|w| !w.is_empty()).map(String::from).collect()
}

/// The code of a doc comment's examples that run (fences without a
/// language, `rust` or `should_panic`; not `text`, `ignore`, `no_run` …).
fn doc_code(doc: &str) -> Vec<String> {
    let mut blocks = Vec::new();
    // Inside a fence: Some(code) if it runs, None if it is skipped.
    let mut fence: Option<Option<String>> = None;
    for line in doc.lines() {
        match (line.trim().strip_prefix("```"), fence.as_mut()) {
            (Some(_), Some(_)) => blocks.extend(fence.take().flatten()),
            (Some(info), None) => {
                let runs = info.split(',').all(|w| matches!(w.trim(), "" | "rust" | "should_panic"));
                fence = Some(runs.then(String::new));
            }
            (None, Some(Some(code))) => {
                code.push_str(line);
                code.push('\n');
            }
            (None, _) => {}
        }
    }
    blocks
}

/// The doc examples of a file's items, each a test.
fn doc_examples(inner: &[Attribute], items: &[Item], file: &str, out: &mut Vec<Test>) {
    let mut add = |what: String, attrs: &[Attribute]| {
        for (i, code) in doc_code(&doc_text(attrs)).into_iter().enumerate() {
            let suffix = if i == 0 { String::new() } else { format!(" #{}", i + 1) };
            out.push(Test {
                name: format!("doc: {file} {what}{suffix}"),
                idents: words_of(&code),
                krate: String::new(),
            });
        }
    };
    add("(module)".into(), inner);
    let mut nested = Vec::new();
    for item in items {
        match item {
            Item::Fn(f) => add(f.sig.ident.to_string(), &f.attrs),
            Item::Struct(s) => add(s.ident.to_string(), &s.attrs),
            Item::Enum(e) => add(e.ident.to_string(), &e.attrs),
            Item::Trait(t) => add(t.ident.to_string(), &t.attrs),
            Item::Const(c) => add(c.ident.to_string(), &c.attrs),
            Item::Impl(imp) => {
                let owner = type_name(&imp.self_ty).unwrap_or_default();
                for it in &imp.items {
                    if let ImplItem::Fn(m) = it {
                        add(format!("{owner}::{}", m.sig.ident), &m.attrs);
                    }
                }
            }
            Item::Mod(m) => {
                if let Some((_, inner)) = &m.content {
                    nested.push((&m.attrs, inner));
                }
            }
            _ => {}
        }
    }
    for (attrs, inner) in nested {
        doc_examples(attrs, inner, file, out);
    }
}

/// The tests of `#[cfg(test)]` modules in a source file.
fn unit_tests(items: &[Item], file: &str, out: &mut Vec<Test>) {
    for item in items {
        if let Item::Mod(m) = item
            && let Some((_, inner)) = &m.content
        {
            if is_cfg_test(&m.attrs) {
                file_tests(inner, file, out);
            } else {
                unit_tests(inner, file, out);
            }
        }
    }
}

/// The tests of a file (or of a test module), each with the identifiers of
/// its body and of every helper of the file it calls.
fn file_tests(items: &[Item], file: &str, out: &mut Vec<Test>) {
    let mut helpers: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    let mut tests: Vec<(String, BTreeSet<String>)> = Vec::new();
    collect_fns(items, &mut helpers, &mut tests);
    // What the file imports (the crates it tests among them).
    let mut imports = BTreeSet::new();
    for item in items {
        if let Item::Use(u) = item {
            idents_of(u.to_token_stream(), &mut imports);
        }
    }
    for (name, mut idents) in tests {
        close_over(&mut idents, &helpers);
        idents.extend(imports.iter().cloned());
        out.push(Test { name: format!("{file}::{name}"), idents, krate: String::new() });
    }
}

fn collect_fns(
    items: &[Item],
    helpers: &mut BTreeMap<String, BTreeSet<String>>,
    tests: &mut Vec<(String, BTreeSet<String>)>,
) {
    for item in items {
        match item {
            Item::Fn(f) => {
                let mut idents = BTreeSet::new();
                idents_of(f.block.to_token_stream(), &mut idents);
                if f.attrs.iter().any(|a| a.path().segments.last().is_some_and(|s| s.ident == "test")) {
                    tests.push((f.sig.ident.to_string(), idents));
                } else {
                    helpers.entry(f.sig.ident.to_string()).or_default().extend(idents);
                }
            }
            Item::Macro(m) if m.mac.path.segments.last().is_some_and(|s| s.ident == "proptest") => {
                tests.extend(proptest_fns(m.mac.tokens.clone()));
            }
            Item::Mod(m) => {
                if let Some((_, inner)) = &m.content {
                    collect_fns(inner, helpers, tests);
                }
            }
            _ => {}
        }
    }
}

/// The functions of a `proptest! { … }` block: `fn name(args) { body }`.
fn proptest_fns(tokens: TokenStream) -> Vec<(String, BTreeSet<String>)> {
    let mut out = Vec::new();
    let mut iter = tokens.into_iter().peekable();
    while let Some(t) = iter.next() {
        if let TokenTree::Ident(i) = &t
            && i == "fn"
            && let Some(TokenTree::Ident(name)) = iter.next()
        {
            let mut idents = BTreeSet::new();
            for t in iter.by_ref() {
                if let TokenTree::Group(g) = &t {
                    idents_of(g.stream(), &mut idents);
                    if g.delimiter() == Delimiter::Brace {
                        break;
                    }
                }
            }
            out.push((name.to_string(), idents));
        }
    }
    out
}

/// Adds the identifiers of every helper the set names, until nothing changes.
fn close_over(idents: &mut BTreeSet<String>, helpers: &BTreeMap<String, BTreeSet<String>>) {
    let mut seen = BTreeSet::new();
    loop {
        let next: Vec<&String> = idents.iter().filter(|i| helpers.contains_key(*i) && !seen.contains(*i)).collect();
        if next.is_empty() {
            return;
        }
        let next: Vec<String> = next.into_iter().cloned().collect();
        for n in next {
            idents.extend(helpers[&n].iter().cloned());
            seen.insert(n);
        }
    }
}

/// The reproduction items of xtask/src/main.rs's `ITEMS`, each with every
/// identifier its run names (its function and the xtask functions it calls).
fn reproduction_items(src: &Path) -> Result<Vec<(String, BTreeSet<String>)>, String> {
    let mut helpers: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    let mut listed = Vec::new();
    for file in rust_files(src)? {
        let name = file.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
        if name == "trace" || name == "bench_compare" {
            continue;
        }
        let ast = parse(&file)?;
        let mut tests = Vec::new();
        collect_fns(&ast.items, &mut helpers, &mut tests);
        for item in &ast.items {
            if let Item::Const(c) = item
                && c.ident == "ITEMS"
            {
                listed = item_list(&c.expr);
            }
        }
    }
    if listed.is_empty() {
        return Err(format!("no ITEMS list in {}", src.join("main.rs").display()));
    }
    Ok(listed
        .into_iter()
        .map(|(name, run)| {
            let mut idents = BTreeSet::from([run]);
            close_over(&mut idents, &helpers);
            (name, idents)
        })
        .collect())
}

/// `&[("seed000-fig4-5", seed000::fig4_5), …]` → (item name, function name).
fn item_list(expr: &syn::Expr) -> Vec<(String, String)> {
    let syn::Expr::Reference(r) = expr else { return Vec::new() };
    let syn::Expr::Array(a) = r.expr.as_ref() else { return Vec::new() };
    a.elems
        .iter()
        .filter_map(|e| {
            let syn::Expr::Tuple(t) = e else { return None };
            let mut parts = t.elems.iter();
            let Some(syn::Expr::Lit(syn::ExprLit { lit: syn::Lit::Str(name), .. })) = parts.next() else { return None };
            let Some(syn::Expr::Path(p)) = parts.next() else { return None };
            Some((name.value(), p.path.segments.last()?.ident.to_string()))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tags_parse_into_papers_and_beyond() {
        let refs = parse_refs("Sums.\n\n[ref: seed000 eq. (11); seed003 Table 5-1; beyond; support]\n").unwrap();
        assert_eq!(refs.len(), 4);
        assert!(refs.contains(&Ref::Support));
        assert!(refs.contains(&Ref::Paper { id: "seed000".into(), place: "eq. (11)".into() }));
        assert!(refs.contains(&Ref::Beyond));
        assert!(parse_refs("no tag").is_err());
        assert!(parse_refs("[ref: seed009 eq. (1)]").is_err());
        assert!(parse_refs("[ref: seed000]").is_err());
        assert!(parse_refs("[ref: beyond] and [ref: beyond]").is_err());
    }

    #[test]
    fn places_sort_as_numbers() {
        let mut places: Vec<PlaceKey> = ["eq. (10)", "Table 5-1", "eq. (9)", "eq. (5-36)", "Fig. 4"]
            .iter()
            .map(|s| PlaceKey(s.to_string()))
            .collect();
        places.sort();
        let order: Vec<&str> = places.iter().map(|p| p.0.as_str()).collect();
        assert_eq!(order, ["eq. (5-36)", "eq. (9)", "eq. (10)", "Table 5-1", "Fig. 4"]);
    }

    #[test]
    fn tests_are_found_in_proptest_blocks_and_through_helpers() {
        let file: syn::File = syn::parse_str(
            "fn helper() { analyze(); }\n\
             #[test] fn plain() { helper(); }\n\
             proptest! { #[test] fn prop(x in 0..3u8) { let _ = StateSpace::new(x); } }",
        )
        .unwrap();
        let mut out = Vec::new();
        file_tests(&file.items, "t.rs", &mut out);
        let by_name: BTreeMap<&str, &Test> = out.iter().map(|t| (t.name.as_str(), t)).collect();
        assert!(by_name["t.rs::plain"].idents.contains("analyze"));
        assert!(by_name["t.rs::prop"].idents.contains("StateSpace"));
        assert!(by_name["t.rs::prop"].idents.contains("new"));
    }

    #[test]
    fn doc_examples_that_are_not_run_are_not_tests() {
        let code = doc_code("x\n```\nrun_me();\n```\n```text\nnot_me();\n```\n```rust,no_run\nnor_me();\n```\n");
        assert_eq!(code, ["run_me();\n"]);
    }
}
