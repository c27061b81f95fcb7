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
    /// (section, SVG path) of every figure an item wrote.
    figures: Vec<(String, PathBuf)>,
}

impl Report {
    pub fn new(dir: PathBuf) -> Self {
        Report { dir, section: String::new(), checks: Vec::new(), notes: Vec::new(), figures: Vec::new() }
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
    /// Writes `dir/stem.svg` and `.png` and shows the SVG in report.html beside the item's checks.
    pub fn figure(&mut self, figure: &fdcert::figure::Figure, dir: &std::path::Path, stem: &str) {
        let [svg, _png] = figure.write(dir, stem).expect("the reproduction folder is writable");
        self.figures.push((self.section.clone(), svg));
    }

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
        std::fs::write(self.dir.join("report.html"), self.html())?;
        Ok(path)
    }
}

fn escape(t: &str) -> String {
    t.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

impl Report {
    /// report.html: the summary, then each item with its checks, its figures inline and its notes.
    fn html(&self) -> String {
        let mut h = String::from(
            "<!doctype html>\n<html><head><meta charset=\"utf-8\"><title>fdcert reproduction report</title>\n<style>\
             body{font-family:sans-serif;max-width:1100px;margin:2em auto}table{border-collapse:collapse;margin:1em 0}\
             td,th{border:1px solid #bbb;padding:3px 6px;text-align:left;vertical-align:top}\
             .Pass{background:#e8f5e9}.Fail{background:#ffebee}.Paper{background:#fff8e1}.Not{background:#eceff1}\
             </style></head><body>\n<h1>fdcert reproduction report</h1>\n",
        );
        let _ = writeln!(h, "<p>{}</p>\n<ul>", escape(&self.summary()));
        for p in fdcert::papers::ALL {
            let _ = writeln!(h, "<li><code>{}</code>: {}</li>", p.id, escape(&p.citation()));
        }
        h.push_str("</ul>\n");
        let mut sections: Vec<&str> = Vec::new();
        for s in self.checks.iter().map(|c| c.section.as_str()).chain(self.figures.iter().map(|f| f.0.as_str())) {
            if !sections.contains(&s) {
                sections.push(s);
            }
        }
        for section in sections {
            let _ = writeln!(h, "<h2 id=\"{0}\">{0}</h2>", escape(section));
            let rows: Vec<&Check> = self.checks.iter().filter(|c| c.section == section).collect();
            if !rows.is_empty() {
                h.push_str("<table><tr><th>verdict</th><th>claim</th><th>published</th><th>computed</th><th>tolerance</th><th>evidence</th></tr>\n");
                for c in rows {
                    let class = c.verdict.heading().split_whitespace().next().unwrap_or("");
                    let _ = writeln!(
                        h,
                        "<tr class=\"{class}\"><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                        escape(c.verdict.heading()),
                        escape(&c.claim),
                        escape(&c.published),
                        escape(&c.computed),
                        escape(&c.tolerance),
                        escape(&c.evidence)
                    );
                }
                h.push_str("</table>\n");
            }
            for (_, svg) in self.figures.iter().filter(|f| f.0 == section) {
                if let Ok(text) = std::fs::read_to_string(svg) {
                    let _ = writeln!(h, "<div>{text}</div>");
                }
            }
            for (_, text) in self.notes.iter().filter(|n| n.0 == section) {
                let _ = writeln!(h, "<p>{}</p>", escape(text));
            }
        }
        h.push_str("</body></html>\n");
        h
    }
}
