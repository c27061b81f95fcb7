//! The reproduction report: every published number beside the computed one,
//! with its tolerance and a verdict.  Paper discrepancies are listed first.

use std::fmt::Write as _;
use std::path::PathBuf;

/// The three outcomes of a comparison with a published value.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// Our number agrees with the published one within the tolerance.
    Pass,
    /// Our number disagrees: a defect to fix.  `--check` exits non-zero.
    Fail,
    /// The published claim does not hold under the printed inputs, shown by
    /// an independent computation that agrees with ours (named in `evidence`).
    #[allow(dead_code)] // first used by the seed reproductions
    PaperDiscrepancy,
}

/// One row of the report.
#[derive(Debug, Clone)]
pub struct Check {
    pub section: String,
    pub claim: String,
    pub published: String,
    pub computed: String,
    pub tolerance: String,
    pub verdict: Verdict,
    pub evidence: String,
}

/// The report being built.
pub struct Report {
    dir: PathBuf,
    section: String,
    checks: Vec<Check>,
    notes: Vec<(String, String)>,
}

impl Report {
    pub fn new(dir: PathBuf) -> Self {
        Report { dir, section: String::new(), checks: Vec::new(), notes: Vec::new() }
    }

    /// Start the section of one reproduction item.
    pub fn section(&mut self, name: &str) {
        self.section = name.to_string();
    }

    /// Record one comparison.
    pub fn check(
        &mut self,
        claim: &str,
        published: &str,
        computed: &str,
        tolerance: &str,
        verdict: Verdict,
        evidence: &str,
    ) {
        self.checks.push(Check {
            section: self.section.clone(),
            claim: claim.into(),
            published: published.into(),
            computed: computed.into(),
            tolerance: tolerance.into(),
            verdict,
            evidence: evidence.into(),
        });
    }

    /// Record a paragraph (a table of computed values, a reading that was
    /// chosen) shown under the current item after the verdict tables.
    pub fn note(&mut self, text: &str) {
        self.notes.push((self.section.clone(), text.to_string()));
    }

    /// The output directory (target/reproduce).
    pub fn dir(&self) -> &std::path::Path {
        &self.dir
    }

    pub fn len(&self) -> usize {
        self.checks.len()
    }

    pub fn count(&self, v: Verdict) -> usize {
        self.checks.iter().filter(|c| c.verdict == v).count()
    }

    /// Write report.md and return its path.
    pub fn write(&self) -> std::io::Result<PathBuf> {
        std::fs::create_dir_all(&self.dir)?;
        let mut md = String::from("# fdcert reproduction report\n\n");
        let _ = writeln!(
            md,
            "{} checks: {} pass, {} fail, {} paper discrepancies.\n",
            self.len(),
            self.count(Verdict::Pass),
            self.count(Verdict::Fail),
            self.count(Verdict::PaperDiscrepancy)
        );
        if self.checks.is_empty() {
            md.push_str("No seed has been reproduced yet.\n");
        }
        let order = [Verdict::PaperDiscrepancy, Verdict::Fail, Verdict::Pass];
        for v in order {
            let rows: Vec<&Check> = self.checks.iter().filter(|c| c.verdict == v).collect();
            if rows.is_empty() {
                continue;
            }
            let _ = writeln!(md, "## {v:?}\n");
            md.push_str("| item | claim | published | computed | tolerance | evidence |\n|---|---|---|---|---|---|\n");
            for c in rows {
                let _ = writeln!(
                    md,
                    "| {} | {} | {} | {} | {} | {} |",
                    c.section, c.claim, c.published, c.computed, c.tolerance, c.evidence
                );
            }
            md.push('\n');
        }
        if !self.notes.is_empty() {
            md.push_str("## Notes\n\n");
            for (section, text) in &self.notes {
                let _ = writeln!(md, "### {section}\n\n{text}\n");
            }
        }
        let path = self.dir.join("report.md");
        std::fs::write(&path, md)?;
        Ok(path)
    }
}
