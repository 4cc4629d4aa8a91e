//! The sweep description (TOML): methods, a base configuration, grid axes and seeded random axes;
//! parsing, validation of every value before anything runs, and the expansion into runs.

use std::path::Path;

use fosmc::controller::Method;
use fosmc::error::{Error, Result};
use toml::{Table, Value};

use super::generators::{axis_values, random_spec, spec_error, RandomSpec};
use super::path;
use super::random::unit_samples;
use crate::ReproduceConfig;

/// One grid axis: a configuration path and the values it takes, in order.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// Dotted path into reproduce's configuration, e.g. `controller.beta`.
    pub path: String,
    /// The values, each already of the field's type.
    pub values: Vec<Value>,
}

/// A parsed and fully validated sweep.
///
/// The points are the cartesian product of the grid axes (first axis slowest, last fastest), each
/// combined with every random sample (innermost); with no grid axes there is one grid point, with no
/// `[random]` one sample. The runs are the methods (outermost, in the order given) times the points.
/// **Run id** = `method_index · points + point_index`, counted from 0: the id of a run depends only on
/// the spec file, so a run's full configuration can always be rebuilt from the file and its id.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepSpec {
    /// Methods, in the order given (default: `base.methods`, i.e. all six).
    pub methods: Vec<Method>,
    /// The configuration every run starts from (reproduce's TOML schema).
    pub base: ReproduceConfig,
    /// The grid axes, in file order.
    pub axes: Vec<Axis>,
    /// The random axes, if any.
    pub random: Option<RandomSpec>,
    base_tree: Table,
    samples: Vec<Vec<f64>>,
}

/// One run: a method at one point of the sweep, with its complete configuration.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Run {
    /// Stable id (see [`SweepSpec`]).
    pub id: usize,
    /// The method.
    pub method: Method,
    /// Index of the point (the same for every method).
    pub point: usize,
    /// The value of each column of [`SweepSpec::columns`], in order.
    pub values: Vec<Value>,
    /// Everything `reproduce` would run for this point, with `methods = [method]`.
    pub config: ReproduceConfig,
}

/// Put the library's validation message on the path of the axis: `invalid value for `beta`` becomes
/// `invalid value for `controller.beta`` when the failing field is the one the axis set.
fn on_path(path: &str, value: &Value, err: Error) -> Error {
    match err {
        Error::InvalidParameter { field, value: v, expected }
            if path == field || path.ends_with(&format!(".{field}")) =>
        {
            Error::InvalidParameter { field: path.to_string(), value: v, expected }
        }
        other => Error::Config(format!("{path} = {}: {other}", path::cell(value))),
    }
}

/// The configuration at `tree` (base with values set), checked as `reproduce` checks it.
fn resolve(tree: &Table, methods: &[Method]) -> Result<ReproduceConfig> {
    let mut cfg: ReproduceConfig =
        Value::Table(tree.clone()).try_into().map_err(|e: toml::de::Error| Error::Config(e.to_string()))?;
    cfg.methods = methods.to_vec();
    cfg.validate()?;
    Ok(cfg)
}

impl SweepSpec {
    /// Read a spec file; errors are prefixed with the file name.
    pub fn from_toml_file(file: &Path) -> Result<Self> {
        crate::config::parse_file(file, Self::from_toml_str)
    }

    /// Parse TOML text.
    pub fn from_toml_str(text: &str) -> Result<Self> {
        let table: Table = toml::from_str(text).map_err(|e: toml::de::Error| Error::Config(e.to_string()))?;
        Self::from_table(&table)
    }

    /// Build from a parsed TOML table (also what the Python module hands over for a dict), and check
    /// every axis value, every random range and every point before anything runs.
    pub fn from_table(table: &Table) -> Result<Self> {
        let mut base_text = Table::new();
        let mut methods = None;
        let mut axes = Vec::new();
        let mut random = None;
        for (key, value) in table {
            match key.as_str() {
                "methods" => {
                    let names =
                        value.as_array().ok_or_else(|| spec_error("methods", value, "a list of method names"))?;
                    let list = names
                        .iter()
                        .map(|n| {
                            n.as_str()
                                .ok_or_else(|| spec_error("methods", n, "a method name"))
                                .and_then(Method::from_name)
                        })
                        .collect::<Result<Vec<_>>>()?;
                    methods = Some(list);
                }
                "base" => base_text = value.as_table().ok_or_else(|| spec_error("base", value, "a table"))?.clone(),
                "axes" => {
                    let t = value.as_table().ok_or_else(|| spec_error("axes", value, "a table of path = values"))?;
                    axes = t
                        .iter()
                        .map(|(p, v)| Ok(Axis { path: p.clone(), values: axis_values(p, v)? }))
                        .collect::<Result<_>>()?;
                }
                "random" => random = Some(random_spec(value)?),
                other => return Err(spec_error("sweep spec", other, "top-level keys methods, base, axes, random")),
            }
        }
        let base: ReproduceConfig =
            Value::Table(base_text).try_into().map_err(|e: toml::de::Error| Error::Config(format!("[base]: {e}")))?;
        let methods = methods.unwrap_or_else(|| base.methods.clone());
        let base = ReproduceConfig { methods: methods.clone(), ..base };
        base.validate()?;
        let base_tree = Table::try_from(&base).map_err(|e| Error::Config(format!("[base]: {e}")))?;
        let mut spec = SweepSpec { methods, base, axes, random, base_tree, samples: Vec::new() };
        spec.check_axes()?;
        if let Some(r) = &spec.random {
            spec.samples = unit_samples(r.n, r.axes.len(), r.seed, r.sampling)
                .into_iter()
                .map(|u| r.axes.iter().zip(u).map(|(a, u)| a.at(u)).collect())
                .collect();
        }
        for p in 0..spec.points() {
            let (tree, values) = spec.point_tree(p)?;
            resolve(&tree, &spec.methods).map_err(|e| {
                let at: Vec<String> =
                    spec.columns().iter().zip(&values).map(|(c, v)| format!("{c} = {}", path::cell(v))).collect();
                Error::Config(format!("at the point {}: {e}", at.join(", ")))
            })?;
        }
        Ok(spec)
    }

    /// Every axis value alone on the base (so the message names the one value), paths unique and not
    /// nested in one another, random axes on float fields.
    fn check_axes(&mut self) -> Result<()> {
        let columns = self.columns();
        for (i, a) in columns.iter().enumerate() {
            for b in &columns[..i] {
                if a == b || a.starts_with(&format!("{b}.")) || b.starts_with(&format!("{a}.")) {
                    return Err(spec_error("axis path", a, &format!("a path that no other axis sets (`{b}` does)")));
                }
            }
        }
        for axis in &mut self.axes {
            for v in &mut axis.values {
                let mut tree = self.base_tree.clone();
                *v = path::set(&mut tree, &axis.path, v)?;
                resolve(&tree, &self.methods).map_err(|e| on_path(&axis.path, v, e))?;
            }
        }
        if let Some(r) = &self.random {
            for a in &r.axes {
                let mut tree = self.base_tree.clone();
                let current = path::lookup(&mut tree, &a.path)?;
                if !current.is_float() {
                    return Err(spec_error(&a.path, current.type_str(), "a float field for a random axis"));
                }
                for end in [a.lo, a.hi] {
                    let mut tree = self.base_tree.clone();
                    let v = path::set(&mut tree, &a.path, &Value::Float(end))?;
                    resolve(&tree, &self.methods).map_err(|e| on_path(&a.path, &v, e))?;
                }
            }
        }
        Ok(())
    }

    /// Column names of the point: the grid axes' paths, then the random axes' paths.
    pub fn columns(&self) -> Vec<String> {
        let random = self.random.iter().flat_map(|r| r.axes.iter().map(|a| a.path.clone()));
        self.axes.iter().map(|a| a.path.clone()).chain(random).collect()
    }

    /// Number of grid points (1 with no grid axes).
    pub fn grid_points(&self) -> usize {
        self.axes.iter().map(|a| a.values.len()).product()
    }

    /// Number of points: grid points × random samples.
    pub fn points(&self) -> usize {
        self.grid_points() * self.random.as_ref().map_or(1, |r| r.n)
    }

    /// Number of runs: methods × points.
    pub fn run_count(&self) -> usize {
        self.methods.len() * self.points()
    }

    /// Index of each grid axis's value at grid point `g` (first axis slowest).
    pub fn grid_index(&self, mut g: usize) -> Vec<usize> {
        let mut idx = vec![0; self.axes.len()];
        for (slot, axis) in idx.iter_mut().zip(&self.axes).rev() {
            *slot = g % axis.values.len();
            g /= axis.values.len();
        }
        idx
    }

    /// The grid point and random sample of point `p`.
    pub fn split_point(&self, p: usize) -> (usize, usize) {
        let r = self.random.as_ref().map_or(1, |r| r.n);
        (p / r, p % r)
    }

    /// The column values of point `p`.
    pub fn point_values(&self, p: usize) -> Vec<Value> {
        let (g, r) = self.split_point(p);
        let grid = self.axes.iter().zip(self.grid_index(g)).map(|(a, i)| a.values[i].clone());
        let random = self.samples.get(r).into_iter().flatten().map(|v| Value::Float(*v));
        grid.chain(random).collect()
    }

    fn point_tree(&self, p: usize) -> Result<(Table, Vec<Value>)> {
        let values = self.point_values(p);
        let mut tree = self.base_tree.clone();
        for (column, v) in self.columns().iter().zip(&values) {
            path::set(&mut tree, column, v)?;
        }
        Ok((tree, values))
    }

    /// The method and point of run `id`; `None` past the last run.
    pub fn method_and_point(&self, id: usize) -> Option<(Method, usize)> {
        (id < self.run_count()).then(|| (self.methods[id / self.points()], id % self.points()))
    }

    /// The number of trials at a point with these column values (`trials` may be an axis).
    pub fn trials_at(&self, values: &[Value]) -> usize {
        let column = self.columns().iter().position(|c| c == "trials");
        column.and_then(|i| values[i].as_integer()).map_or(self.base.trials, |t| t as usize)
    }

    /// Run `id` with its complete configuration; `None` past the last run.
    pub fn run(&self, id: usize) -> Option<Run> {
        let (method, point) = self.method_and_point(id)?;
        let (tree, values) = self.point_tree(point).expect("checked when the spec was parsed");
        let config = resolve(&tree, &[method]).expect("checked when the spec was parsed");
        Some(Run { id, method, point, values, config })
    }

    /// The spec in canonical form: every base field spelled out, every generator expanded to its values,
    /// the random section as given. It parses back to the same spec; a sweep directory keeps it as
    /// `sweep.toml` so that a resumed sweep can check it continues the same one.
    pub fn canonical_toml(&self) -> String {
        let mut top = Table::new();
        top.insert(
            "methods".into(),
            Value::Array(self.methods.iter().map(|m| Value::String(m.name().into())).collect()),
        );
        let mut base = self.base_tree.clone();
        base.remove("methods");
        top.insert("base".into(), Value::Table(base));
        let axes: Table = self.axes.iter().map(|a| (a.path.clone(), Value::Array(a.values.clone()))).collect();
        top.insert("axes".into(), Value::Table(axes));
        if let Some(r) = &self.random {
            let mut t = Table::new();
            t.insert("n".into(), Value::Integer(r.n as i64));
            t.insert("seed".into(), Value::Integer(r.seed as i64));
            t.insert("sampling".into(), Value::String(r.sampling.name().into()));
            let axes: Table = r
                .axes
                .iter()
                .map(|a| {
                    let kind = if a.log { "loguniform" } else { "uniform" };
                    let range: Table = [(kind.to_string(), Value::Array(vec![Value::Float(a.lo), Value::Float(a.hi)]))]
                        .into_iter()
                        .collect();
                    (a.path.clone(), Value::Table(range))
                })
                .collect();
            t.insert("axes".into(), Value::Table(axes));
            top.insert("random".into(), Value::Table(t));
        }
        toml::to_string(&top).expect("a TOML table serialises")
    }
}

impl Run {
    /// The run as self-contained TOML text, to send to another process or machine (a Dask worker):
    /// [`Run::from_payload`] gives it back exactly (floats are written in round-trip form), so the
    /// worker needs neither the spec nor to expand it again.
    pub fn to_payload(&self) -> String {
        toml::to_string(self).expect("a run serialises")
    }

    /// Read a run written by [`Run::to_payload`], checking its configuration as `reproduce` would.
    pub fn from_payload(text: &str) -> Result<Run> {
        let run: Run = toml::from_str(text).map_err(|e: toml::de::Error| Error::Config(format!("run payload: {e}")))?;
        run.config.validate()?;
        Ok(run)
    }

    /// The run as a `reproduce` configuration file: `fosmc reproduce --config FILE` computes the same
    /// tracking metrics (the step test it adds is not part of a sweep).
    pub fn reproduce_toml(&self, columns: &[String]) -> String {
        let mut text = format!("# sweep run {} ({}):", self.id, self.method);
        for (c, v) in columns.iter().zip(&self.values) {
            text.push_str(&format!(" {c} = {}", path::cell(v)));
        }
        text.push('\n');
        text + &toml::to_string(&self.config).expect("a configuration serialises")
    }
}
