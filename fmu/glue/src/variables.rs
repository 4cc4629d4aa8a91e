//! The variable table: one list per FMU that drives the getters and setters, the generated
//! `modelDescription.xml`, the README tables and the GUID.
//!
//! Each [`Variable`] carries its FMI attributes and the two accessors that read and write it in the
//! model struct. Start values are not written in the table: they are read with the getter from the
//! freshly instantiated model ([`crate::model::Model::instantiate`]), which is built from the library's
//! defaults, so the XML cannot disagree with the library.

use std::sync::Arc;

/// An FMI attribute's enumeration: each variant with the word the XML writes for it ([`Causality::name`]
/// etc.), so that a variant and its word are written in one place.
macro_rules! attribute {
    ($(#[$doc:meta])* $name:ident { $($(#[$variant_doc:meta])* $variant:ident = $word:literal,)+ }) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        pub enum $name {
            $($(#[$variant_doc])* $variant,)+
        }

        impl $name {
            /// The attribute value.
            pub fn name(self) -> &'static str {
                match self {
                    $($name::$variant => $word,)+
                }
            }
        }
    };
}

attribute! {
    /// FMI 2.0 `causality`.
    Causality {
        /// Set by the user before initialization.
        Parameter = "parameter",
        /// Computed from parameters during initialization.
        CalculatedParameter = "calculatedParameter",
        /// Set by the master at communication points.
        Input = "input",
        /// Read by the master.
        Output = "output",
        /// Internal (here: constants for information).
        Local = "local",
    }
}

attribute! {
    /// FMI 2.0 `variability`.
    Variability {
        /// Never changes.
        Constant = "constant",
        /// Fixed after initialization.
        Fixed = "fixed",
        /// Changes only at communication points (piecewise constant).
        Discrete = "discrete",
        /// May change at any time.
        Continuous = "continuous",
    }
}

attribute! {
    /// FMI 2.0 `initial` (absent for inputs, which always have a start value).
    Initial {
        /// The start value is the value (written into the XML).
        Exact = "exact",
        /// Computed by the FMU during initialization (no start value; listed in `InitialUnknowns`).
        Calculated = "calculated",
    }
}

/// An FMI Enumeration type: items numbered 1, 2, ... in the order given.
#[derive(Debug, Clone, Copy)]
pub struct EnumType {
    /// Type name in `TypeDefinitions`.
    pub name: &'static str,
    /// What it selects.
    pub description: &'static str,
    /// `(item name, description)` of each item, in value order; taken from the library's `ALL` lists.
    pub items: fn() -> Vec<(&'static str, &'static str)>,
}

impl EnumType {
    /// The item names, value 1 first.
    pub fn item_names(&self) -> Vec<&'static str> {
        (self.items)().into_iter().map(|(n, _)| n).collect()
    }

    /// `"1 = a, 2 = b, ..."`, for error messages and docs.
    pub fn legend(&self) -> String {
        self.item_names().iter().enumerate().map(|(i, n)| format!("{} = {n}", i + 1)).collect::<Vec<_>>().join(", ")
    }

    /// Name of the item with `value`, if there is one.
    pub fn item(&self, value: i32) -> Option<&'static str> {
        usize::try_from(value).ok().and_then(|v| v.checked_sub(1)).and_then(|i| self.item_names().get(i).copied())
    }
}

/// A reader of a variable of type `T` in model `M`: the one kind of accessor every variable has, a closure,
/// so that a table built at run time (e.g. from an MJCF) can capture what it reads (a joint's index, a
/// field's function). Shared (`Arc`), so that an instance's lookup table holds its own handle of each
/// accessor next to the checks of its value reference (no detour through the variable table on every get
/// and set). A plain `Arc<dyn Fn>`: boxing the closure inside the `Arc` (so that a call need not work out
/// from the vtable where the closure starts) was measured side by side and did not pay (`cargo bench -p
/// fosmc-fmu --bench controller_step`, two rounds each: a controller sample through the glue, `direct/ismc`,
/// 112-122 ns plain against 115-142 ns boxed; `direct/rfismsc_fast` 414-439 ns against 392-438 ns).
pub type Getter<M, T> = Arc<dyn Fn(&M) -> T + Send + Sync>;
/// A writer of a variable of type `T` in model `M` (shared as [`Getter`]).
pub type Setter<M, T> = Arc<dyn Fn(&mut M, T) + Send + Sync>;

/// A closure a [`Getter`] is made of: it reads a `T` in model `M`.
pub trait GetFn<M, T>: Fn(&M) -> T + Send + Sync + 'static {}
impl<M, T, F: Fn(&M) -> T + Send + Sync + 'static> GetFn<M, T> for F {}

/// A closure a [`Setter`] is made of: it writes a `T` into model `M`.
pub trait SetFn<M, T>: Fn(&mut M, T) + Send + Sync + 'static {}
impl<M, T, F: Fn(&mut M, T) + Send + Sync + 'static> SetFn<M, T> for F {}

/// How a variable is read and written, by FMI base type, with its [`Getter`] and [`Setter`]. Range checks
/// of parameters happen at `fmi2ExitInitializationMode`.
pub enum Access<M> {
    /// `fmi2GetReal` / `fmi2SetReal`, with the unit of the value.
    Real {
        /// Unit name (one of the `UnitDefinitions`), if it has one.
        unit: Option<&'static str>,
        /// Reader.
        get: Getter<M, f64>,
        /// Writer (None: read-only).
        set: Option<Setter<M, f64>>,
    },
    /// `fmi2GetInteger` / `fmi2SetInteger`.
    Integer {
        /// Reader.
        get: Getter<M, i32>,
        /// Writer.
        set: Option<Setter<M, i32>>,
    },
    /// An Enumeration, accessed as an Integer (1-based item value).
    Enumeration {
        /// Its type.
        ty: &'static EnumType,
        /// Reader.
        get: Getter<M, i32>,
        /// Writer.
        set: Option<Setter<M, i32>>,
    },
    /// `fmi2GetBoolean` / `fmi2SetBoolean`.
    Boolean {
        /// Reader.
        get: Getter<M, bool>,
        /// Writer.
        set: Option<Setter<M, bool>>,
    },
    /// `fmi2GetString` (read-only here).
    String {
        /// Reader.
        get: Getter<M, String>,
    },
}

impl<M> Access<M> {
    /// A settable Real.
    pub fn real(unit: Option<&'static str>, get: impl GetFn<M, f64>, set: impl SetFn<M, f64>) -> Self {
        Access::Real { unit, get: Arc::new(get), set: Some(Arc::new(set)) }
    }

    /// A read-only Real.
    pub fn real_out(unit: Option<&'static str>, get: impl GetFn<M, f64>) -> Self {
        Access::Real { unit, get: Arc::new(get), set: None }
    }

    /// A settable Integer.
    pub fn integer(get: impl GetFn<M, i32>, set: impl SetFn<M, i32>) -> Self {
        Access::Integer { get: Arc::new(get), set: Some(Arc::new(set)) }
    }

    /// A read-only Integer.
    pub fn integer_out(get: impl GetFn<M, i32>) -> Self {
        Access::Integer { get: Arc::new(get), set: None }
    }

    /// A settable Enumeration of type `ty`.
    pub fn enumeration(ty: &'static EnumType, get: impl GetFn<M, i32>, set: impl SetFn<M, i32>) -> Self {
        Access::Enumeration { ty, get: Arc::new(get), set: Some(Arc::new(set)) }
    }

    /// A settable Boolean.
    pub fn boolean(get: impl GetFn<M, bool>, set: impl SetFn<M, bool>) -> Self {
        Access::Boolean { get: Arc::new(get), set: Some(Arc::new(set)) }
    }

    /// A read-only String.
    pub fn string(get: impl GetFn<M, String>) -> Self {
        Access::String { get: Arc::new(get) }
    }

    /// Its base type's name in the host's standard: FMI 3.0's when `fmi3` ([`type_word`]).
    pub fn type_name_in(&self, fmi3: bool) -> &'static str {
        type_word(self.type_name(), fmi3)
    }

    /// FMI 2.0 base type name: `Real`, `Integer`, `Enumeration`, `Boolean` or `String`.
    pub fn type_name(&self) -> &'static str {
        match self {
            Access::Real { .. } => "Real",
            Access::Integer { .. } => "Integer",
            Access::Enumeration { .. } => "Enumeration",
            Access::Boolean { .. } => "Boolean",
            Access::String { .. } => "String",
        }
    }

    /// Whether the variable has a setter.
    pub fn is_settable(&self) -> bool {
        match self {
            Access::Real { set, .. } => set.is_some(),
            Access::Integer { set, .. } | Access::Enumeration { set, .. } => set.is_some(),
            Access::Boolean { set, .. } => set.is_some(),
            Access::String { .. } => false,
        }
    }

    /// The current value, printed as in the XML (`start` attribute) and the README.
    pub fn format_value(&self, model: &M) -> String {
        match self {
            Access::Real { get, .. } => format_real(get(model)),
            Access::Integer { get, .. } | Access::Enumeration { get, .. } => get(model).to_string(),
            Access::Boolean { get, .. } => get(model).to_string(),
            Access::String { get } => get(model),
        }
    }
}

/// Shortest decimal that reads back to the same f64 (Rust's `Debug` formatting, valid `xs:double`).
pub fn format_real(v: f64) -> String {
    format!("{v:?}")
}

/// The value references of one block of a table, numbered from the table's order: each [`VrBlock::next_vr`]
/// is the one after the last, from the block's first. No number is kept by hand, and a variable appended to
/// a block leaves every number users already have as it was (a test of each FMU pins them).
#[derive(Debug)]
pub struct VrBlock(u32);

impl VrBlock {
    /// A block whose first variable is `first`.
    pub const fn from(first: u32) -> Self {
        VrBlock(first)
    }

    /// The next variable's value reference.
    pub fn next_vr(&mut self) -> u32 {
        self.0 += 1;
        self.0 - 1
    }
}

/// One scalar variable of an FMU.
pub struct Variable<M> {
    /// Name (flat naming convention).
    pub name: String,
    /// Value reference: stable and unique within the FMU (a table numbers its blocks with [`VrBlock`]).
    pub vr: u32,
    /// One line for the XML and the README.
    pub description: String,
    /// FMI causality.
    pub causality: Causality,
    /// FMI variability.
    pub variability: Variability,
    /// FMI initial (None for inputs).
    pub initial: Option<Initial>,
    /// Base type and accessors.
    pub access: Access<M>,
    /// For `initial = calculated`: the names of the parameters its initial value depends on.
    pub depends_on: Vec<String>,
    /// For outputs: the names of the inputs it depends on directly (direct feedthrough, `ModelStructure`).
    pub feedthrough: Vec<String>,
}

impl<M> Variable<M> {
    fn new(
        vr: u32,
        name: impl Into<String>,
        description: impl Into<String>,
        (causality, variability, initial): (Causality, Variability, Option<Initial>),
        access: Access<M>,
    ) -> Self {
        Variable {
            name: name.into(),
            vr,
            description: description.into(),
            causality,
            variability,
            initial,
            access,
            depends_on: Vec::new(),
            feedthrough: Vec::new(),
        }
    }

    /// A parameter: `fixed`, `exact`, settable until `fmi2ExitInitializationMode`.
    pub fn parameter(vr: u32, name: impl Into<String>, description: impl Into<String>, access: Access<M>) -> Self {
        Self::new(vr, name, description, (Causality::Parameter, Variability::Fixed, Some(Initial::Exact)), access)
    }

    /// An input: read by the FMU at every `fmi2DoStep`.
    pub fn input(vr: u32, name: impl Into<String>, description: impl Into<String>, access: Access<M>) -> Self {
        let variability =
            if matches!(access, Access::Real { .. }) { Variability::Continuous } else { Variability::Discrete };
        Self::new(vr, name, description, (Causality::Input, variability, None), access)
    }

    /// An output with the given variability and initial.
    pub fn output(
        vr: u32,
        name: impl Into<String>,
        description: impl Into<String>,
        variability: Variability,
        initial: Initial,
        access: Access<M>,
    ) -> Self {
        Self::new(vr, name, description, (Causality::Output, variability, Some(initial)), access)
    }

    /// A calculated parameter, computed at initialization from `depends_on`.
    pub fn calculated(
        vr: u32,
        name: impl Into<String>,
        description: impl Into<String>,
        depends_on: &[&str],
        access: Access<M>,
    ) -> Self {
        let kind = (Causality::CalculatedParameter, Variability::Fixed, Some(Initial::Calculated));
        Self::new(vr, name, description, kind, access).depending_on(depends_on)
    }

    /// A local constant (information for the user).
    pub fn constant(vr: u32, name: impl Into<String>, description: impl Into<String>, access: Access<M>) -> Self {
        Self::new(vr, name, description, (Causality::Local, Variability::Constant, Some(Initial::Exact)), access)
    }

    /// Set the parameters an `initial = calculated` variable is computed from (for `InitialUnknowns`).
    pub fn depending_on(mut self, depends_on: &[&str]) -> Self {
        self.depends_on = depends_on.iter().map(|d| d.to_string()).collect();
        self
    }

    /// Declare that this output follows the named inputs directly (direct feedthrough).
    pub fn with_feedthrough<S: AsRef<str>>(mut self, inputs: &[S]) -> Self {
        self.feedthrough = inputs.iter().map(|d| d.as_ref().to_string()).collect();
        self
    }

    /// Whether the XML carries a start value for it.
    pub fn has_start(&self) -> bool {
        self.initial != Some(Initial::Calculated)
    }

    /// Unit of a Real variable.
    pub fn unit(&self) -> Option<&'static str> {
        match &self.access {
            Access::Real { unit, .. } => *unit,
            _ => None,
        }
    }
}

/// What is wrong with a variable table, naming the variables.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum TableError {
    /// Two variables of one name or one value reference.
    #[error("`{name}` (vr {vr}) clashes with `{other}` (vr {other_vr})")]
    Clash {
        /// The later variable.
        name: String,
        /// Its value reference.
        vr: u32,
        /// The earlier one.
        other: String,
        /// Its value reference.
        other_vr: u32,
    },
    /// A parameter or input without a setter, or another variable with one.
    #[error("`{name}`: a {causality} must {}have a setter", if *settable { "" } else { "not " })]
    Setter {
        /// The variable.
        name: String,
        /// Its causality.
        causality: &'static str,
        /// Whether it must have one.
        settable: bool,
    },
    /// A dependency on a variable that is not a parameter of the table.
    #[error("`{name}` depends on `{on}`, which is not a parameter of the table")]
    DependsOn {
        /// The variable.
        name: String,
        /// What it names.
        on: String,
    },
    /// Direct feedthrough declared other than from an input to an output.
    #[error("`{name}` declares direct feedthrough from `{from}`: only outputs may, from inputs")]
    Feedthrough {
        /// The variable.
        name: String,
        /// What it names.
        from: String,
    },
}

/// Check a table's invariants: unique names and value references, setters exactly on parameters and
/// inputs, dependencies that name parameters of the same table. Returns the first problem found.
pub fn check_table<M>(table: &[Variable<M>]) -> Result<(), TableError> {
    for (i, v) in table.iter().enumerate() {
        if let Some(w) = table[..i].iter().find(|w| w.name == v.name || w.vr == v.vr) {
            return Err(TableError::Clash { name: v.name.clone(), vr: v.vr, other: w.name.clone(), other_vr: w.vr });
        }
        let settable = matches!(v.causality, Causality::Parameter | Causality::Input);
        if v.access.is_settable() != settable {
            return Err(TableError::Setter { name: v.name.clone(), causality: v.causality.name(), settable });
        }
        let find = |d: &String| table.iter().find(|w| w.name == *d);
        if let Some(d) = v.depends_on.iter().find(|d| find(d).is_none_or(|w| w.causality != Causality::Parameter)) {
            return Err(TableError::DependsOn { name: v.name.clone(), on: d.clone() });
        }
        let from_input = |d: &&String| find(d).is_some_and(|w| w.causality == Causality::Input);
        if let Some(d) = v.feedthrough.iter().find(|d| !(from_input(d) && v.causality == Causality::Output)) {
            return Err(TableError::Feedthrough { name: v.name.clone(), from: d.clone() });
        }
    }
    Ok(())
}

/// An FMI 2.0 base type's name in FMI 3.0's words when `fmi3` (`Real` is `Float64`, `Integer` is `Int32`;
/// the others keep their names, as FMI 3.0's own types do).
pub fn type_word(fmi2_name: &str, fmi3: bool) -> &str {
    match (fmi2_name, fmi3) {
        ("Real", true) => "Float64",
        ("Integer", true) => "Int32",
        (name, _) => name,
    }
}
