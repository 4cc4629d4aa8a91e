use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// The six methods compared in the paper (SPEC §3 table).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize, PartialOrd, Ord)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// ISMC, method 1: eq. (13) without the network.
    #[default]
    Ismc,
    /// RISM, method 2: eq. (13).
    Rism,
    /// FISM (fractional reaching law), method 3: eq. (32) without the network.
    Fism,
    /// RFISM, method 4: eq. (32).
    Rfism,
    /// FISMSC (fractional surface), method 5: eq. (28) without the network.
    Fismsc,
    /// RFISMSC, method 6: eq. (28), the paper's proposal.
    Rfismsc,
}

/// Which sliding surface a method uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Surface {
    /// s = c e + ė (eq. 3).
    Classic,
    /// s = c e + D^(β-1) ė (eq. 24).
    Fractional,
}

/// Which reaching law a method uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ReachingLaw {
    /// ṡ = -λ sign(s) - k s (eq. 6, 27).
    Exponential,
    /// D^β s = -k sign(s), so ṡ = -k D^(1-β) sign(s) (eq. 30, 31).
    Fractional,
}

impl Method {
    /// All six, in the paper's order.
    pub const ALL: [Method; 6] =
        [Method::Ismc, Method::Rism, Method::Fism, Method::Rfism, Method::Fismsc, Method::Rfismsc];

    /// SPEC name (`ismc`, ...).
    pub fn name(self) -> &'static str {
        match self {
            Method::Ismc => "ismc",
            Method::Rism => "rism",
            Method::Fism => "fism",
            Method::Rfism => "rfism",
            Method::Fismsc => "fismsc",
            Method::Rfismsc => "rfismsc",
        }
    }

    /// The paper's label (`ISMC`, ...).
    pub fn paper_name(self) -> &'static str {
        match self {
            Method::Ismc => "ISMC",
            Method::Rism => "RISM",
            Method::Fism => "FISM",
            Method::Rfism => "RFISM",
            Method::Fismsc => "FISMSC",
            Method::Rfismsc => "RFISMSC",
        }
    }

    /// Parse a SPEC name.
    pub fn from_name(name: &str) -> Result<Self> {
        Method::ALL
            .into_iter()
            .find(|m| m.name() == name.to_ascii_lowercase())
            .ok_or_else(|| Error::invalid("method", name, "one of ismc, rism, fism, rfism, fismsc, rfismsc"))
    }

    /// The sliding surface.
    pub fn surface(self) -> Surface {
        match self {
            Method::Fismsc | Method::Rfismsc => Surface::Fractional,
            _ => Surface::Classic,
        }
    }

    /// The reaching law.
    pub fn reaching_law(self) -> ReachingLaw {
        match self {
            Method::Fism | Method::Rfism => ReachingLaw::Fractional,
            _ => ReachingLaw::Exponential,
        }
    }

    /// Whether the RBF network and its robust term are in the loop.
    pub fn uses_rbf(self) -> bool {
        matches!(self, Method::Rism | Method::Rfism | Method::Rfismsc)
    }

    /// The same method without the network (the one each RBF variant is compared against).
    pub fn without_rbf(self) -> Method {
        match self {
            Method::Rism => Method::Ismc,
            Method::Rfism => Method::Fism,
            Method::Rfismsc => Method::Fismsc,
            m => m,
        }
    }
}

impl std::fmt::Display for Method {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Method {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        Method::from_name(s)
    }
}
