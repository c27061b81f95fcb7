//! The papers fdcert implements (docs/papers.md): their short ids, which
//! name reproduction items and files, and how outputs cite them.

use serde_json::{Value, json};

/// One paper.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Paper {
    /// The stable short id (`seed000` …), used in reproduction item names and file names.
    pub id: &'static str,
    /// The authors.
    pub authors: &'static str,
    /// The title.
    pub title: &'static str,
    /// How tables, figures and messages cite it.
    pub short: &'static str,
}

/// Wheeler, Seiler, Packard & Balas: the time-varying metrics under Markov fault chains.
pub const WHEELER: Paper = Paper {
    id: "seed000",
    authors: "Timothy J. Wheeler, Peter Seiler, Andrew K. Packard, Gary J. Balas",
    title: "Performance Analysis of LTV Fault Detection Schemes with Additive Faults",
    short: "Wheeler et al.",
};

/// Hu & Seiler: the worst-case false alarm probability per window.
pub const HU_SEILER_WORST_CASE: Paper = Paper {
    id: "seed001",
    authors: "Bin Hu, Peter Seiler",
    title: "Worst-Case False Alarm Analysis of Fault Detection Systems",
    short: "Hu & Seiler (worst-case false alarm)",
};

/// Hu & Seiler 2015: the duplex actuator system switched by FDI.
pub const HU_SEILER_2015: Paper = Paper {
    id: "seed002",
    authors: "Bin Hu, Peter Seiler",
    title: "A Probabilistic Method for Certification of Analytically Redundant Systems",
    short: "Hu & Seiler 2015",
};

/// Weiss, Pattipati, Willsky, Eterno & Crawford 1985: robust parity relations for the F-100 engine.
pub const WEISS_1985: Paper = Paper {
    id: "seed003",
    authors: "Jerold L. Weiss, Krishna R. Pattipati, Alan S. Willsky, John S. Eterno, John T. Crawford",
    title: "Robust Detection/Isolation/Accommodation for Sensor Failures (NASA CR-174797, 1985)",
    short: "Weiss et al. 1985",
};

/// All four, in id order.
pub const ALL: [Paper; 4] = [WHEELER, HU_SEILER_WORST_CASE, HU_SEILER_2015, WEISS_1985];

impl Paper {
    /// "Authors, Title".
    ///
    /// [ref: support]
    pub fn citation(&self) -> String {
        format!("{}, {}", self.authors, self.title)
    }

    /// The `reference` object of a JSON document: its id and its citation.
    ///
    /// [ref: support]
    pub fn json(&self) -> Value {
        json!({ "id": self.id, "citation": self.citation() })
    }

    /// The paper with this short id.
    ///
    /// [ref: support]
    pub fn by_id(id: &str) -> Option<Paper> {
        ALL.into_iter().find(|p| p.id == id)
    }
}
