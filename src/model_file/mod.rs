//! Model files: the whole rotor model as a TOML file (feature `serde`).
//!
//! A [`ModelFile`] describes everything [`RotorBuilder`] takes: materials, shaft segments,
//! disks, point masses, linear bearings, magnetic bearings (actuator geometry, bias current,
//! controllers), constraints, gravity and the beam theory; and the loads and damping that act
//! on the rotor without being part of it: unbalances, thermal moments, Rayleigh damping. Units
//! are SI, and keys are the names of the Rust fields and builder setters (`youngs_modulus`,
//! `outer_diameter`, `kp`, …).
//!
//! - [`ModelFile::from_path`], [`ModelFile::from_toml_str`]: read a file and validate it
//!   completely (everything [`RotorBuilder::build`] checks, the loads and damping on the built
//!   rotor, and the file's own rules);
//! - [`ModelFile::build`]: the [`Rotor`]; [`ModelFile::to_builder`]: the builder, to add more
//!   in code;
//! - [`ModelFile::unbalance_load`], [`ModelFile::thermal_load`],
//!   [`ModelFile::rayleigh_damping`], [`ModelFile::damping_matrix`]: the loads and damping on
//!   that rotor, `None` where the file has none;
//! - [`ModelFile::to_toml_string`]: the file again (read back, it gives an equal `ModelFile`).
//!
//! ```
//! use rotordyn::ModelFile;
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/models/paper_rotor.toml");
//! let rotor = ModelFile::from_path(path)?.build()?;
//! assert_eq!(rotor.n_nodes(), 16);
//! assert_eq!(rotor.supports().len(), 2);
//! # Ok::<(), rotordyn::Error>(())
//! ```
//!
//! # Errors name the place in the file
//!
//! Every error of a file is an [`Error::ModelFile`] with the 1-based line and column of the
//! offending text: syntax errors, unknown keys (every table denies them), duplicate keys,
//! values of the wrong type, and invalid values alike. Its message starts with the key path of
//! what the error is about: the entry, with 0-based indices like the model's own messages
//! (`shaft[2]`, `magnetic_bearing[0].controller`), and the key when the error has one
//! (`shaft[2].length`, `constraint[0].dofs`); an invalid value is reported at its key if the
//! entry has it, else at the entry's header:
//!
//! ```
//! use rotordyn::{Error, ModelFile};
//! let text = r#"
//! [[material]]
//! name = "steel"
//! density = 7850.0
//! youngs_modulus = 200e9
//! poisson_ratio = 0.3
//!
//! [[shaft]]
//! length = -0.5
//! outer_diameter = 0.05
//! material = "steel"
//! "#;
//! let Err(Error::ModelFile { line, column, message }) = ModelFile::from_toml_str(text) else {
//!     panic!("a negative length is an error");
//! };
//! assert_eq!((line, column), (9, 10));
//! assert!(message.starts_with("shaft[0].length: invalid shaft segment 0: length = -0.5"));
//! ```
//!
//! A `ModelFile` changed or made in code has no text of its own: the positions of the errors
//! of [`to_builder`](ModelFile::to_builder) and [`build`](ModelFile::build) then refer to the
//! file [`to_toml_string`](ModelFile::to_toml_string) writes. A file that cannot be read is an
//! [`Error::Io`].
//!
//! # Hostile input
//!
//! The reader's contract, whatever the text (the test suite checks it on randomly mutated
//! copies of the shipped files, and on every number of them set to 0, −1, NaN, ±inf, 1e300
//! and 1e-300: `tests/hostile_input_files.rs`):
//!
//! - it returns a [`ModelFile`] or an error as above, and never panics;
//! - every number of a file it accepts is finite: `nan` and `inf` are an error at their key
//!   (by the model's check of that value, else by the reader's own);
//! - numbers in messages are written compactly (`1e300`, never hundreds of digits);
//! - an error of a model constructor or of [`RotorBuilder::build`] is reported at the entry
//!   it came from, and at the key it names or, where the model checks several keys together
//!   (a bearing's coefficients, a temperature table), at the key that fails on its own;
//! - a file asks for at most [`MAX_ELEMENTS`] shaft elements, checked before any is built.
//!
//! Values in range but absurd (a 1e300 m shaft) are for the model's own checks to reject;
//! what they let through is built as given. The command-line runner `rotordyn` (feature
//! `cli`) reports an error of a file with exit code 2, an error of the analysis with exit code
//! 1, and never writes a partial or non-finite result (`docs/cli.md`, "Exit codes", "Limits").
//!
//! # The schema
//!
//! | section | Rust | what |
//! |---|---|---|
//! | `name`, `description` | `Option<String>` | free text, not used by the model |
//! | `gravity = [gx, gy, gz]` | [`RotorBuilder::gravity`] | m/s², default `[0, -9.80665, 0]` |
//! | `beam_theory` | [`BeamTheory`] | `"timoshenko"` (default), `"rayleigh"`, `"euler_bernoulli"`; a `[[shaft]]` entry may set its own, and its switches and κ |
//! | `[[material]]` | [`MaterialEntry`] | materials, named |
//! | `[[shaft]]` | [`ShaftEntry`] | shaft segments, left to right |
//! | `[[disk]]` | [`DiskEntry`] | rigid disks |
//! | `[[point_mass]]` | [`PointMassEntry`] | point masses |
//! | `[[linear_bearing]]` | [`LinearBearingEntry`] | constant or tabulated bearings |
//! | `[[magnetic_bearing]]` | [`MagneticBearingEntry`] | active magnetic bearings |
//! | `[[constraint]]` | [`ConstraintEntry`] | fixed DOFs |
//! | `[[unbalance]]` | [`UnbalanceEntry`] | unbalances → [`UnbalanceLoad`] |
//! | `[[thermal_moment]]` | [`ThermalMomentEntry`] | sectional thermal moments → [`ThermalLoad`] |
//! | `[thermal]` | [`ThermalEntry`] | model and frame of the thermal load |
//! | `[rayleigh_damping]` | [`RayleighDampingEntry`] | [`RayleighDamping`] and [`RayleighBasis`] |
//!
//! Things attached to the shaft give their place as `node = N` (index from 0 at the left end)
//! or `position = z` (metres from the left end, which must be a node), exactly one of the two.
//! The rotor's supports are the linear bearings in file order, then the magnetic bearings in
//! file order (the order of [`Rotor::supports`] and of the static support forces). Every key,
//! unit and default is listed in `docs/model-files.md`; the types below document them too.
//!
//! # An annotated example
//!
//! `examples/models/overhung_rotor.toml`, which uses every section:
//!
//! ```toml
#![doc = include_str!("../../examples/models/overhung_rotor.toml")]
//! ```
//!
//! # Design
//!
//! The file is read into its own types ([`MaterialEntry`], [`ShaftEntry`], …) rather than
//! through serde on the model's types: the file's choices (`node` or `position`,
//! `poisson_ratio` or `shear_modulus`, `dofs` or `kind`, one or two controllers) are spelled
//! as plain optional keys where the model has enums, the AMB actuator and controller keep their
//! parameters private behind validating builders (the file calls their public setters), and
//! the file format stays stable when the Rust types change. Only the plain enums
//! [`Dof`](crate::Dof), [`BeamTheory`], [`ThermalLoadModel`](crate::ThermalLoadModel) and
//! [`ThermalFrame`](crate::ThermalFrame) derive serde themselves.
//!
//! Each `[[section]]` entry type turns an entry into what it adds to the builder (a private
//! trait), and [`ModelFile`] lists the sections in order; adding a section is one type, one
//! field and one line. Values are validated by the model's own checks, never restated here:
//! materials by [`Material::validate`](crate::Material::validate), bearings by their
//! constructors, everything else by [`RotorBuilder::build`]. When that fails, the entry to
//! blame is the first one, in file order, whose addition makes the builder fail; it is found
//! by bisection over the entries, rebuilding (only on the error path).
//!
//! The load and damping sections are not builder items: they are read against the built rotor
//! (their nodes resolved by [`Rotor::node_at`], their values validated by [`UnbalanceLoad::new`],
//! [`ThermalLoad::at_nodes`] and the [`RayleighDamping`] constructors, the entry to blame found
//! by the same bisection). Reading a file checks them all; only the undamped modal analysis
//! that gives ω₁, ω₂ of damping ratios without frequencies waits for
//! [`ModelFile::rayleigh_damping`], as it costs a dense eigenproblem. The accessors take the
//! rotor rather than building it again, and position their errors, like [`ModelFile::build`],
//! in the text of [`ModelFile::to_toml_string`].

mod bearing;
mod constraint;
mod damping;
mod load;
mod magnetic;
mod mass;
mod material;
mod shaft;
pub(crate) mod source;

pub use bearing::{Coefficient, LinearBearingEntry};
pub use constraint::{ConstraintEntry, ConstraintKind};
pub use damping::{DampingBasis, RayleighDampingEntry};
pub use load::{ThermalEntry, ThermalMomentEntry, UnbalanceEntry};
pub use magnetic::{ActuatorEntry, ControllerEntry, MagneticBearingEntry};
pub use mass::{DiskEntry, PointMassEntry};
pub use material::{MaterialEntry, TableEntry};
pub use shaft::ShaftEntry;

use crate::damping::{RayleighBasis, RayleighDamping};
use crate::element::BeamTheory;
use crate::error::{Error, Result};
use crate::load::{ThermalLoad, UnbalanceLoad};
use crate::model::{GlobalMatrix, Location, Rotor, RotorBuilder};
use crate::support::Support;
use serde::{Deserialize, Serialize};
use source::{FileError, KeyPath};
use std::path::Path;
use std::sync::Arc;

/// A whole rotor model as read from or written to a TOML file; see the [module
/// docs](self) for the schema and an example.
///
/// The fields are the file's top-level keys and `[[section]]` arrays (array fields are named
/// like the TOML section, in the singular: `shaft` holds the `[[shaft]]` entries). The struct
/// is `#[non_exhaustive]`, as later versions add sections: make one with
/// [`ModelFile::default`] and fill it, or read it from a file.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[non_exhaustive]
pub struct ModelFile {
    /// A name for the model.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// A description: what the model is and where its numbers come from.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// Gravitational acceleration `[gx, gy, gz]` \[m/s²\]; default `[0, −9.80665, 0]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gravity: Option<[f64; 3]>,
    /// Beam model of the shaft segments that do not set their own ([`ShaftEntry`]); default
    /// [`BeamTheory::Timoshenko`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub beam_theory: Option<BeamTheory>,
    /// `[[material]]`: the materials shaft segments refer to by name.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub material: Vec<MaterialEntry>,
    /// `[[shaft]]`: the shaft segments, left to right.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub shaft: Vec<ShaftEntry>,
    /// `[[disk]]`: rigid disks.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub disk: Vec<DiskEntry>,
    /// `[[point_mass]]`: point masses.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub point_mass: Vec<PointMassEntry>,
    /// `[[linear_bearing]]`: linear bearings, the first supports of the rotor.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub linear_bearing: Vec<LinearBearingEntry>,
    /// `[[magnetic_bearing]]`: magnetic bearings, the supports after the linear bearings.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub magnetic_bearing: Vec<MagneticBearingEntry>,
    /// `[[constraint]]`: fixed DOFs.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub constraint: Vec<ConstraintEntry>,
    /// `[[unbalance]]`: unbalances, the load of [`ModelFile::unbalance_load`].
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub unbalance: Vec<UnbalanceEntry>,
    /// `[[thermal_moment]]`: sectional thermal moments, the load of
    /// [`ModelFile::thermal_load`].
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub thermal_moment: Vec<ThermalMomentEntry>,
    /// `[thermal]`: the model and frame of the thermal load.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub thermal: Option<ThermalEntry>,
    /// `[rayleigh_damping]`: the damping of [`ModelFile::rayleigh_damping`] and
    /// [`ModelFile::damping_matrix`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rayleigh_damping: Option<RayleighDampingEntry>,
}

impl ModelFile {
    /// Reads a model from TOML text and validates it completely.
    ///
    /// # Errors
    /// [`Error::ModelFile`], with the line and column in `text`, for a syntax error, an unknown
    /// key, a missing required key, a value of the wrong type, or a value the model rejects.
    pub fn from_toml_str(text: &str) -> Result<Self> {
        let file: Self = toml::from_str(text).map_err(|e| source::parse_error(text, &e))?;
        file.assemble()
            .and_then(|(_, rotor)| file.check_loads(&rotor))
            .map_err(|e| e.locate(text))?;
        // A number the model accepted without checking it: never NaN or infinite.
        if let Some(error) = source::non_finite_number(text) {
            return Err(error);
        }
        Ok(file)
    }

    /// Reads a model from a TOML file and validates it completely.
    ///
    /// # Errors
    /// [`Error::Io`] if the file cannot be read (or is not UTF-8); else as
    /// [`ModelFile::from_toml_str`].
    pub fn from_path(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        let text = crate::error::read_text(path)?;
        Self::from_toml_str(&text)
    }

    /// The model as TOML text; [`ModelFile::from_toml_str`] reads it back to an equal
    /// `ModelFile`. Comments of a file that was read are not kept.
    ///
    /// # Errors
    /// [`Error::ModelFile`] (line and column 0) if the toml crate cannot write the model.
    pub fn to_toml_string(&self) -> Result<String> {
        toml::to_string(self).map_err(|e| Error::ModelFile {
            line: 0,
            column: 0,
            message: format!("cannot write the model as TOML: {e}"),
        })
    }

    /// A builder holding the whole model, validated: its [`build`](RotorBuilder::build)
    /// succeeds unless more is added to it.
    ///
    /// # Errors
    /// [`Error::ModelFile`] as [`ModelFile::from_toml_str`], positioned in the text of
    /// [`ModelFile::to_toml_string`] (the model has no text of its own).
    pub fn to_builder(&self) -> Result<RotorBuilder> {
        self.assemble()
            .map(|(builder, _)| builder)
            .map_err(|e| self.locate(&e))
    }

    /// The rotor.
    ///
    /// # Errors
    /// As [`ModelFile::to_builder`].
    pub fn build(&self) -> Result<Rotor> {
        self.assemble()
            .map(|(_, rotor)| rotor)
            .map_err(|e| self.locate(&e))
    }

    /// The `[[unbalance]]` entries as a load on `rotor`, the rotor of this file
    /// ([`build`](ModelFile::build)); `None` if the file has none.
    ///
    /// # Errors
    /// [`Error::ModelFile`] for an invalid entry (a node out of range of `rotor`, a position
    /// that is not a node, a non-finite value, both or neither of the alternative keys),
    /// positioned in the text of [`ModelFile::to_toml_string`]. A file read with
    /// [`ModelFile::from_toml_str`] or [`ModelFile::from_path`] has been checked already: its
    /// load does not fail on its own rotor.
    pub fn unbalance_load(&self, rotor: &Rotor) -> Result<Option<UnbalanceLoad>> {
        load::unbalance_load(&self.unbalance, rotor).map_err(|e| self.locate(&e))
    }

    /// The `[[thermal_moment]]` entries as a load on `rotor`, the rotor of this file, with the
    /// model and frame of `[thermal]`; `None` if the file has no thermal moments.
    ///
    /// # Errors
    /// As [`ModelFile::unbalance_load`]; also a node given twice.
    pub fn thermal_load(&self, rotor: &Rotor) -> Result<Option<ThermalLoad>> {
        load::thermal_load(&self.thermal_moment, self.thermal.as_ref(), rotor)
            .map_err(|e| self.locate(&e))
    }

    /// The `[rayleigh_damping]` coefficients and basis on `rotor`, the rotor of this file;
    /// `None` if the file has no such table. Coefficients given by damping ratios alone are
    /// computed here, from the undamped modal analysis of `rotor`
    /// ([`RayleighDamping::from_rotor`]); reading the file checks everything else.
    ///
    /// # Errors
    /// [`Error::ModelFile`] as [`ModelFile::unbalance_load`], and the errors of the modal
    /// analysis (fewer than two distinct natural frequencies), at the table.
    pub fn rayleigh_damping(
        &self,
        rotor: &Rotor,
    ) -> Result<Option<(RayleighDamping, RayleighBasis)>> {
        damping::rayleigh_damping(self.rayleigh_damping.as_ref(), rotor, true)
            .map_err(|e| self.locate(&e))
    }

    /// The global damping matrix `η M + β K` of `[rayleigh_damping]`
    /// ([`RayleighDamping::matrix`]) on `rotor`, the rotor of this file, e.g. for
    /// [`HarmonicResponse::damping`](crate::HarmonicResponse::damping); `None` without the
    /// table.
    ///
    /// # Errors
    /// As [`ModelFile::rayleigh_damping`].
    pub fn damping_matrix(&self, rotor: &Rotor) -> Result<Option<GlobalMatrix>> {
        let Some(damping) = self.rayleigh_damping(rotor)? else {
            return Ok(None);
        };
        damping::matrix(rotor, damping)
            .map(Some)
            .map_err(|e| self.locate(&e))
    }

    /// Checks the load and damping sections on the file's `rotor`, all but the modal analysis
    /// of damping ratios without frequencies.
    fn check_loads(&self, rotor: &Rotor) -> std::result::Result<(), FileError> {
        load::unbalance_load(&self.unbalance, rotor)?;
        load::thermal_load(&self.thermal_moment, self.thermal.as_ref(), rotor)?;
        damping::rayleigh_damping(self.rayleigh_damping.as_ref(), rotor, false)?;
        Ok(())
    }

    /// Positions an error in the text this model writes.
    fn locate(&self, error: &FileError) -> Error {
        match self.to_toml_string() {
            Ok(text) => error.locate(&text),
            Err(e) => e,
        }
    }

    /// The builder without any entry: the settings that cannot fail.
    fn base(&self) -> RotorBuilder {
        RotorBuilder::new().beam_theory(self.beam_theory.unwrap_or_default())
    }

    /// What every entry adds to the builder, in the order the builder validates them: shaft
    /// segments first, as everything else refers to their nodes.
    fn items(&self) -> std::result::Result<Vec<Item>, FileError> {
        let context = Context {
            materials: material::Materials::new(&self.material)?,
            beam_theory: self.beam_theory.unwrap_or_default(),
        };
        self.check_size()?;
        let mut items = Vec::new();
        add_section(&mut items, "shaft", &self.shaft, &context)?;
        add_section(&mut items, "disk", &self.disk, &context)?;
        add_section(&mut items, "point_mass", &self.point_mass, &context)?;
        add_section(&mut items, "linear_bearing", &self.linear_bearing, &context)?;
        add_section(
            &mut items,
            "magnetic_bearing",
            &self.magnetic_bearing,
            &context,
        )?;
        add_section(&mut items, "constraint", &self.constraint, &context)?;
        if let Some(g) = self.gravity {
            items.push(Item {
                path: KeyPath::root().key("gravity"),
                add: Box::new(move |b| b.gravity(g)),
            });
        }
        Ok(items)
    }

    /// At most [`MAX_ELEMENTS`] shaft elements in all: a guard against a typo (or a hostile
    /// file) asking for more memory than the machine has.
    fn check_size(&self) -> std::result::Result<(), FileError> {
        let mut total = 0usize;
        for (i, segment) in self.shaft.iter().enumerate() {
            total = total.saturating_add(segment.elements);
            if total > MAX_ELEMENTS {
                return Err(FileError::at(
                    KeyPath::root().key("shaft").index(i).key("elements"),
                    format!("the shaft would have {total} elements; at most {MAX_ELEMENTS}"),
                ));
            }
        }
        Ok(())
    }

    /// The validated builder and its rotor.
    fn assemble(&self) -> std::result::Result<(RotorBuilder, Rotor), FileError> {
        let items = self.items()?;
        let builder = items.iter().fold(self.base(), |b, item| (item.add)(b));
        match builder.clone().build() {
            Ok(rotor) => Ok((builder, rotor)),
            Err(error) => Err(blame(self.base(), &items, &error)),
        }
    }
}

/// The most shaft elements a model file may ask for, in all its `[[shaft]]` entries: the
/// builder's cap, [`limits::MAX_ELEMENTS`](crate::limits::MAX_ELEMENTS).
pub use crate::limits::MAX_ELEMENTS;

/// The entry that makes the builder fail with `error`: the first entry, in file order, that
/// makes a build of the entries up to it fail, with that build's error.
///
/// A build of the first n entries fails for every n beyond that entry, as an added entry never
/// repairs an earlier one (the builder validates items one by one, and a duplicate constraint
/// stays a duplicate), except that the first shaft segment ends [`Error::EmptyModel`], which is
/// therefore not counted as a failure. So the entry is found by bisection, in a few builds.
fn blame(base: RotorBuilder, items: &[Item], error: &Error) -> FileError {
    let failure = |n: usize| {
        let builder = items[..n]
            .iter()
            .fold(base.clone(), |b, item| (item.add)(b));
        match builder.build() {
            Ok(_) | Err(Error::EmptyModel) => None,
            Err(e) => Some(e),
        }
    };
    match first_failure(items.len(), failure) {
        Some((i, e)) => FileError::from_error(&items[i].path, &e),
        None => FileError::from_error(&KeyPath::root(), error),
    }
}

/// The first of `len` entries whose addition fails, with its error: the index `n − 1` of the
/// smallest `n` ≥ 1 with `failure(n)` an error, where `failure(n)` is that of the first `n`
/// entries, none for `n = 0`, and every `n` beyond a failing one fails too. Found by
/// bisection; `None` if all `len` entries do not fail.
fn first_failure(len: usize, failure: impl Fn(usize) -> Option<Error>) -> Option<(usize, Error)> {
    // The first `lo` entries pass, all of them (`hi`) fail.
    let (mut lo, mut hi) = (0, len);
    while hi - lo > 1 {
        let mid = lo + (hi - lo) / 2;
        if failure(mid).is_some() {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let index = hi.checked_sub(1)?;
    failure(hi).map(|e| (index, e))
}

/// What an entry adds to the builder.
type Add = Box<dyn Fn(RotorBuilder) -> RotorBuilder>;

/// One entry's addition and its place in the file.
struct Item {
    path: KeyPath,
    add: Add,
}

/// What earlier sections define for later ones.
struct Context {
    materials: material::Materials,
    /// The file's beam theory, on which the `[[shaft]]` entries set their switches.
    beam_theory: BeamTheory,
}

/// An entry of a `[[section]]` that adds to the rotor builder.
trait Entry {
    /// The entry's addition, or why it is invalid; `path` is its place in the file.
    fn to_item(&self, context: &Context, path: &KeyPath) -> std::result::Result<Add, FileError>;
}

/// Adds the items of the entries of section `key`.
fn add_section<E: Entry>(
    items: &mut Vec<Item>,
    key: &'static str,
    entries: &[E],
    context: &Context,
) -> std::result::Result<(), FileError> {
    let section = KeyPath::root().key(key);
    for (i, entry) in entries.iter().enumerate() {
        let path = section.index(i);
        let add = entry.to_item(context, &path)?;
        items.push(Item { path, add });
    }
    Ok(())
}

/// The location given by `node` or `position` (exactly one) of the entry at `path`.
fn location(
    node: Option<usize>,
    position: Option<f64>,
    path: &KeyPath,
) -> std::result::Result<Location, FileError> {
    match (node, position) {
        (Some(n), None) => Ok(Location::Node(n)),
        (None, Some(z)) => Ok(Location::Position(z)),
        (Some(_), Some(_)) => Err(both(path, "node", "position")),
        (None, None) => Err(neither(path, "node", "position")),
    }
}

/// Adds `support` acting at `at` and sensing `sensor_node` (default `at`).
fn support_at(at: Location, sensor_node: Option<usize>, support: Arc<dyn Support>) -> Add {
    let sensor = sensor_node.map_or(at, Location::Node);
    Box::new(move |b| b.support_shared(at, sensor, Arc::clone(&support)))
}

/// Both of two alternative keys `a` and `b` of the table at `path` are given (reported at `b`).
fn both(path: &KeyPath, a: &str, b: &'static str) -> FileError {
    FileError::at(path.key(b), format!("give `{a}` or `{b}`, not both"))
}

/// Key `a` of the table at `path` is given without key `b`, which goes with it.
fn needs(path: &KeyPath, a: &str, b: &str) -> FileError {
    FileError::at(path.clone(), format!("`{a}` needs `{b}`"))
}

/// Neither of two alternative keys of the table at `path` is given.
fn neither(path: &KeyPath, a: &str, b: &str) -> FileError {
    FileError::at(path.clone(), format!("needs `{a}` or `{b}`"))
}
