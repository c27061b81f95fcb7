//! The reproduction report: every published number beside the computed one,
//! with its tolerance and a verdict.  Paper discrepancies are listed first.

use std::fmt::Write as _;
use std::path::PathBuf;

/// The outcomes of a comparison with a published value.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// Our number agrees with the published one within the tolerance.
    Pass,
    /// Our number disagrees: a defect to fix.  `--check` exits non-zero.
    Fail,
    /// The published claim does not hold under the printed inputs, shown by
    /// an independent computation that agrees with ours (named in `evidence`).
    PaperDiscrepancy,
    /// The comparison could not fail: its band or tolerance admits (almost)
    /// every possible value, so it certifies nothing (the reason in `evidence`).
    NotJudged,
    /// Published data against published data: the paper's internal
    /// consistency, not a reproduction (kept out of the pass count).
    Consistency,
}

impl Verdict {
    /// The heading of its table in the report.
    fn heading(self) -> &'static str {
        match self {
            Verdict::Pass => "Pass",
            Verdict::Fail => "Fail",
            Verdict::PaperDiscrepancy => "Paper discrepancy",
            Verdict::NotJudged => "Not judged (uninformative band or tolerance)",
            Verdict::Consistency => "The paper's internal consistency (not counted as reproductions)",
        }
    }

    /// Pass or Fail by a comparison.
    pub fn of(holds: bool) -> Verdict {
        if holds { Verdict::Pass } else { Verdict::Fail }
    }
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

    /// The counts, one line: pass / fail / paper discrepancy / not judged, and
    /// the internal-consistency checks apart.
    pub fn summary(&self) -> String {
        format!(
            "{} checks: {} pass, {} fail, {} paper discrepancies, {} not judged; {} internal-consistency checks of the \
             papers' own data beside them",
            self.len() - self.count(Verdict::Consistency),
            self.count(Verdict::Pass),
            self.count(Verdict::Fail),
            self.count(Verdict::PaperDiscrepancy),
            self.count(Verdict::NotJudged),
            self.count(Verdict::Consistency)
        )
    }

    /// Write report.md and return its path.
    pub fn write(&self) -> std::io::Result<PathBuf> {
        std::fs::create_dir_all(&self.dir)?;
        let mut md = String::from("# fdcert reproduction report\n\n");
        let _ = writeln!(md, "{}\n", self.summary());
        md.push_str("Items are named by the short id of their paper (docs/papers.md):\n\n");
        for p in fdcert::papers::ALL {
            let _ = writeln!(md, "- `{}`: {}", p.id, p.citation());
        }
        md.push_str("- `certify`: the certify chain (docs/certify.md) on its examples\n\n");
        if self.checks.is_empty() {
            md.push_str("No paper has been reproduced yet.\n");
        }
        let order = [Verdict::PaperDiscrepancy, Verdict::Fail, Verdict::NotJudged, Verdict::Pass, Verdict::Consistency];
        for v in order {
            let rows: Vec<&Check> = self.checks.iter().filter(|c| c.verdict == v).collect();
            if rows.is_empty() {
                continue;
            }
            let _ = writeln!(md, "## {}\n", v.heading());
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
