//! Value reference → what `fmi2Get*`/`fmi2Set*` need of a variable, worked out once per table: its
//! accessors (shared handles of the table's), its position in the table, and the states in which it may
//! be set. A get or set then takes one array entry per value reference and calls the accessor in it;
//! only a refused value reference goes back to the variable table to say why (the messages are
//! [`crate::instance`]'s). Before, every value reference went through the table's 160-byte entries, a
//! dependent load more on the path of every value.

use crate::state_machine::Mode;
use crate::variables::{Access, Causality, Getter, Setter, Variable};

/// A variable's accessors as the get/set functions group the types: Integers and Enumerations share
/// `fmi2GetInteger`/`fmi2SetInteger`; Strings are read through the table (they allocate anyway).
pub(crate) enum Accessors<M> {
    /// `fmi2GetReal`/`fmi2SetReal`.
    Real(Getter<M, f64>, Option<Setter<M, f64>>),
    /// `fmi2GetInteger`/`fmi2SetInteger` (Integer and Enumeration).
    Integer(Getter<M, i32>, Option<Setter<M, i32>>),
    /// `fmi2GetBoolean`/`fmi2SetBoolean`.
    Boolean(Getter<M, bool>, Option<Setter<M, bool>>),
    /// `fmi2GetString`.
    String,
}

impl<M> Accessors<M> {
    fn of(access: &Access<M>) -> Self {
        match access {
            Access::Real { get, set, .. } => Accessors::Real(get.clone(), set.clone()),
            Access::Integer { get, set } | Access::Enumeration { get, set, .. } => {
                Accessors::Integer(get.clone(), set.clone())
            }
            Access::Boolean { get, set } => Accessors::Boolean(get.clone(), set.clone()),
            Access::String { .. } => Accessors::String,
        }
    }
}

/// A variable's reader and writer of type `T` (no writer: read-only).
pub(crate) type ReadWrite<'a, M, T> = (&'a Getter<M, T>, &'a Option<Setter<M, T>>);

/// A base type of the get/set functions that read and write through a slot (FMI 2.0's Real, Integer and
/// Boolean): its name and its accessors, so that one get and one set serve the three.
pub(crate) trait BaseType: Copy + std::fmt::Display + 'static {
    /// Its FMI 2.0 name.
    const NAME: &'static str;
    /// Whether a value may be set: Reals must be finite; every Integer and Boolean may.
    const IS_VALID: fn(Self) -> bool;
    /// A variable's reader and writer of this type; None for a variable of another type.
    fn accessors<M>(access: &Accessors<M>) -> Option<ReadWrite<'_, M, Self>>;
}

/// [`BaseType`] of each type, named as its variant of [`Accessors`].
macro_rules! base_types {
    ($($ty:ty: $variant:ident, $valid:expr;)+) => {$(
        impl BaseType for $ty {
            const NAME: &'static str = stringify!($variant);
            const IS_VALID: fn($ty) -> bool = $valid;
            fn accessors<M>(access: &Accessors<M>) -> Option<ReadWrite<'_, M, $ty>> {
                match access {
                    Accessors::$variant(get, set) => Some((get, set)),
                    _ => None,
                }
            }
        }
    )+};
}

base_types! {
    f64: Real, f64::is_finite;
    i32: Integer, |_| true;
    bool: Boolean, |_| true;
}

/// What a get or set needs to know of one variable.
pub(crate) struct Slot<M> {
    /// Its accessors.
    pub access: Accessors<M>,
    /// Position in the variable table (for messages).
    pub position: u32,
    /// The states ([`Mode::bit`]) in which it may be set (FMI 2.0 section 4.2.4), by causality alone as
    /// `Instance::check_settable` decides: every state for an input, `instantiated` and
    /// `initializationMode` for a parameter, none otherwise.
    pub settable_in: u8,
    /// An output (whose value may follow the inputs through direct feedthrough).
    pub is_output: bool,
}

impl<M> Slot<M> {
    fn of(position: usize, v: &Variable<M>) -> Self {
        let settable_in = match v.causality {
            Causality::Input => u8::MAX,
            Causality::Parameter => Mode::Instantiated.bit() | Mode::InitializationMode.bit(),
            _ => 0,
        };
        Slot {
            access: Accessors::of(&v.access),
            position: position as u32,
            settable_in,
            is_output: v.causality == Causality::Output,
        }
    }

    /// Whether it may be set in `mode`.
    #[inline]
    pub fn settable_in(&self, mode: Mode) -> bool {
        self.settable_in & mode.bit() != 0
    }
}

/// The slot of every value reference of a table: value references up to a bound that keeps the array
/// small (all of them in the tables here) are looked up by index; others by binary search.
pub(crate) struct Lookup<M> {
    /// `dense[vr]`: the slot of `vr`, None for a value reference the table does not have.
    dense: Vec<Option<Slot<M>>>,
    /// `(vr, slot)` of the value references beyond `dense`, sorted.
    sparse: Vec<(u32, Slot<M>)>,
}

impl<M> Lookup<M> {
    /// The slots of `table`. The array covers value references below 1024 + 8 per variable (at most
    /// 2^16): a table with a few huge value references does not allocate for the gaps.
    pub fn new(table: &[Variable<M>]) -> Self {
        let bound = (1024 + 8 * table.len()).min(1 << 16);
        let top = table.iter().map(|v| v.vr as usize).filter(|&vr| vr < bound).max().map_or(0, |m| m + 1);
        let mut dense: Vec<Option<Slot<M>>> = (0..top).map(|_| None).collect();
        let mut sparse = Vec::new();
        for (i, v) in table.iter().enumerate() {
            match dense.get_mut(v.vr as usize) {
                Some(entry) => *entry = Some(Slot::of(i, v)),
                None => sparse.push((v.vr, Slot::of(i, v))),
            }
        }
        sparse.sort_unstable_by_key(|(vr, _)| *vr);
        Lookup { dense, sparse }
    }

    /// The slot of `vr`, None if the table has no such value reference.
    #[inline]
    pub fn get(&self, vr: u32) -> Option<&Slot<M>> {
        match self.dense.get(vr as usize) {
            Some(slot) => slot.as_ref(),
            None => self.sparse.binary_search_by_key(&vr, |(r, _)| *r).ok().map(|i| &self.sparse[i].1),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::variables::{Initial, Variability};

    /// Each slot says what the table says: position, accessors of the right type that read and write the
    /// model, and settable exactly where the standard allows; far value references are found too.
    #[test]
    fn slots_follow_the_table() {
        let table: Vec<Variable<f64>> = vec![
            Variable::parameter(3, "p", "", Access::real(None, |m| *m, |m, v| *m = v)),
            Variable::input(7, "u", "", Access::boolean(|m| *m > 0.0, |m, v| *m = f64::from(u8::from(v)))),
            Variable::output(
                70_000,
                "y",
                "",
                Variability::Discrete,
                Initial::Exact,
                Access::integer_out(|m| *m as i32),
            ),
            Variable::constant(1, "c", "", Access::string(|_| "c".into())),
            Variable::input(4, "w", "", Access::real(None, |m: &f64| -*m, |m, v| *m = -v)),
        ];
        let lookup = Lookup::new(&table);
        let all = [
            Mode::Instantiated,
            Mode::InitializationMode,
            Mode::StepComplete,
            Mode::Terminated,
            Mode::Error,
            Mode::Fatal,
        ];
        let p = lookup.get(3).unwrap();
        assert_eq!(p.position, 0);
        let settable: Vec<_> = all.iter().map(|m| p.settable_in(*m)).collect();
        assert_eq!(settable, [true, true, false, false, false, false]);
        let mut model = 0.0;
        for (vr, read) in [(3, 2.5), (4, -2.5)] {
            match &lookup.get(vr).unwrap().access {
                Accessors::Real(get, Some(set)) => {
                    set(&mut model, read);
                    assert_eq!(get(&model), read, "vr {vr}");
                }
                _ => panic!("vr {vr} is a settable Real"),
            }
        }
        model = 2.5;
        let u = lookup.get(7).unwrap();
        assert!(all.iter().all(|m| u.settable_in(*m)), "an input: the state machine alone decides");
        assert!(matches!(u.access, Accessors::Boolean(_, Some(_))));
        let y = lookup.get(70_000).unwrap();
        assert_eq!((y.position, y.settable_in), (2, 0));
        assert!(matches!(&y.access, Accessors::Integer(get, None) if get(&model) == 2));
        assert!(matches!(lookup.get(1).map(|s| (&s.access, s.settable_in)), Some((Accessors::String, 0))));
        for missing in [0, 2, 8, 69_999, 70_001, u32::MAX] {
            assert!(lookup.get(missing).is_none(), "vr {missing}");
        }
    }
}
