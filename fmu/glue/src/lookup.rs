//! Value reference → variable, with what `fmi2Get*`/`fmi2Set*` check of it worked out once per table:
//! its position, its base type as the get and set functions see it, and the states in which it may be
//! set. A get or set then checks a value reference with one array load and two bit tests, and only a
//! refused one goes back to the table to say why (the messages are [`crate::instance`]'s).

use crate::state_machine::Mode;
use crate::variables::{Access, Causality, Variable};

/// The base type as the get/set functions group them: Integers and Enumerations share
/// `fmi2GetInteger`/`fmi2SetInteger`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Kind {
    /// `fmi2GetReal`/`fmi2SetReal`.
    Real,
    /// `fmi2GetInteger`/`fmi2SetInteger` (Integer and Enumeration).
    Integer,
    /// `fmi2GetBoolean`/`fmi2SetBoolean`.
    Boolean,
    /// `fmi2GetString`/`fmi2SetString`.
    String,
}

impl Kind {
    fn of<M>(access: &Access<M>) -> Kind {
        match access {
            Access::Real { .. } => Kind::Real,
            Access::Integer { .. } | Access::Enumeration { .. } => Kind::Integer,
            Access::Boolean { .. } => Kind::Boolean,
            Access::String { .. } => Kind::String,
        }
    }
}

/// What a get or set needs to know of one variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Slot {
    /// Position in the variable table.
    pub position: u32,
    /// Its base type.
    pub kind: Kind,
    /// The states ([`Mode::bit`]) in which it may be set (FMI 2.0 section 4.2.4): every state for an
    /// input, `instantiated` and `initializationMode` for a parameter, none otherwise.
    pub settable_in: u8,
}

impl Slot {
    fn of<M>(position: usize, v: &Variable<M>) -> Slot {
        // By causality alone, as `Instance::check_settable` decides (a table whose parameters and inputs
        // all have setters is what `check_table` accepts).
        let settable_in = match v.causality {
            Causality::Input => u8::MAX,
            Causality::Parameter => Mode::Instantiated.bit() | Mode::InitializationMode.bit(),
            _ => 0,
        };
        Slot { position: position as u32, kind: Kind::of(&v.access), settable_in }
    }

    /// Whether it is of `kind` and may be set in `mode`.
    #[inline]
    pub fn settable(self, kind: Kind, mode: Mode) -> bool {
        self.kind == kind && self.settable_in & mode.bit() != 0
    }
}

/// The slot of every value reference of a table. Value references below [`Lookup::DENSE`] (all of them
/// in the tables here) are looked up in a direct array; others by binary search.
pub(crate) struct Lookup {
    /// `dense[vr]`: the slot of `vr`, None for a value reference the table does not have.
    dense: Vec<Option<Slot>>,
    /// `(vr, slot)` of the value references ≥ DENSE, sorted.
    sparse: Vec<(u32, Slot)>,
}

impl Lookup {
    /// Value references below this are indexed directly (at most 8 × 2^16 bytes per instance).
    const DENSE: u32 = 1 << 16;

    /// The slots of `table`.
    pub fn new<M>(table: &[Variable<M>]) -> Self {
        let top = table.iter().map(|v| v.vr).filter(|&vr| vr < Self::DENSE).max().map_or(0, |m| m as usize + 1);
        let mut dense = vec![None; top];
        let mut sparse = Vec::new();
        for (i, v) in table.iter().enumerate() {
            if v.vr < Self::DENSE {
                dense[v.vr as usize] = Some(Slot::of(i, v));
            } else {
                sparse.push((v.vr, Slot::of(i, v)));
            }
        }
        sparse.sort_unstable_by_key(|(vr, _)| *vr);
        Lookup { dense, sparse }
    }

    /// The slot of `vr`, None if the table has no such value reference.
    #[inline]
    pub fn get(&self, vr: u32) -> Option<Slot> {
        if vr < Self::DENSE {
            self.dense.get(vr as usize).copied().flatten()
        } else {
            self.sparse.binary_search_by_key(&vr, |(r, _)| *r).ok().map(|i| self.sparse[i].1)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::variables::{Initial, Variability};

    /// Each slot says what the table says: position, type, and settable exactly where the standard allows.
    #[test]
    fn slots_follow_the_table() {
        let table: Vec<Variable<f64>> = vec![
            Variable::parameter(3, "p", "", Access::real(None, |m| *m, |m, v| *m = v)),
            Variable::input(7, "u", "", Access::boolean(|m| *m > 0.0, |m, v| *m = f64::from(u8::from(v)))),
            Variable::output(70_000, "y", "", Variability::Discrete, Initial::Exact, Access::integer_out(|m| *m as i32)),
            Variable::constant(1, "c", "", Access::string(|_| "c".into())),
        ];
        let lookup = Lookup::new(&table);
        let all = [Mode::Instantiated, Mode::InitializationMode, Mode::StepComplete, Mode::Terminated, Mode::Error, Mode::Fatal];
        let p = lookup.get(3).unwrap();
        assert_eq!((p.position, p.kind), (0, Kind::Real));
        let settable: Vec<_> = all.iter().map(|m| p.settable(Kind::Real, *m)).collect();
        assert_eq!(settable, [true, true, false, false, false, false]);
        assert!(!p.settable(Kind::Integer, Mode::Instantiated), "a Real is not set as an Integer");
        let u = lookup.get(7).unwrap();
        assert!(all.iter().all(|m| u.settable(Kind::Boolean, *m)), "an input: the state machine alone decides");
        let y = lookup.get(70_000).unwrap();
        assert_eq!((y.position, y.kind, y.settable_in), (2, Kind::Integer, 0));
        assert_eq!(lookup.get(1).map(|s| (s.kind, s.settable_in)), Some((Kind::String, 0)));
        for missing in [0, 2, 8, 69_999, 70_001, u32::MAX] {
            assert_eq!(lookup.get(missing), None, "vr {missing}");
        }
    }
}
