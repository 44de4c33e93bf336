//! What one run of the comparison is: a controller, a change to the edited scenario that applies
//! to this run alone, and a label — so the same controller can fly twice with different settings
//! (hedging off and on, two kernels) side by side. Runs are told apart by their [`RunId`].

use crate::sim::scenario::{ControllerKind, Scenario, ScenarioError};
use crate::sim::{Simulation, json};
use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};
use std::fmt;

/// One run the comparison flies (persisted with the settings).
///
/// A run without overrides and label — every run the presets make — is written as the bare
/// controller name (`"rkhs_cube"`), exactly as settings saved before run specs existed, so old
/// and new settings files read each other.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(from = "SpecRepr", into = "SpecRepr")]
pub struct RunSpec {
    /// The controller; it replaces the edited scenario's `controller.kind` (an override cannot
    /// change it).
    pub controller: ControllerKind,
    /// A partial scenario written over the edited one for this run only, merged as share links
    /// and sweep points are ([`json::merge`]), e.g. `{"outer_loop": {"dead_zone": 0.1}}`; empty
    /// for none.
    pub overrides: Map<String, Value>,
    /// The name shown in legends and tables; empty means the controller's own name. It is the
    /// run's id, so two runs of one controller need different labels.
    pub label: String,
}

impl RunSpec {
    /// The controller flying the edited scenario as it is.
    #[must_use]
    pub fn plain(controller: ControllerKind) -> Self {
        Self {
            controller,
            overrides: Map::new(),
            label: String::new(),
        }
    }

    /// Whether this is [`Self::plain`] of its controller.
    pub fn is_plain(&self) -> bool {
        self.overrides.is_empty() && self.label.is_empty()
    }

    /// The id: the label, or the controller's JSON name when the label is empty.
    pub fn id(&self) -> RunId {
        if self.label.is_empty() {
            RunId::of(self.controller)
        } else {
            RunId(self.label.clone())
        }
    }

    /// Whether this run has the id `id` (without building the id).
    pub fn has_id(&self, id: &RunId) -> bool {
        if self.label.is_empty() {
            id.0 == self.controller.as_str()
        } else {
            id.0 == self.label
        }
    }

    /// This run's scenario: `edited` with the overrides written over it and this controller.
    /// An override that breaks the scenario is refused with the field path it broke.
    ///
    /// The extensions a controller cannot carry are left out of its run rather than refusing the
    /// whole comparison (SPEC §20, §22 refuse them): online growth (§22) flies only with the
    /// kernel controllers, the inner-loop RKHS term (§20) not with the baseline — so switching
    /// growth on grows the kernel runs while MRAC flies on beside them, as a control engineer
    /// comparing them expects.
    pub fn scenario(&self, edited: &Scenario) -> Result<Scenario, ScenarioError> {
        let mut scenario = if self.overrides.is_empty() {
            edited.clone()
        } else {
            let mut doc = serde_json::to_value(edited)
                .map_err(|e| ScenarioError::new(".", format!("cannot write the scenario: {e}")))?;
            json::merge(&mut doc, Value::Object(self.overrides.clone()));
            Scenario::from_value(doc)?
        };
        scenario.controller.kind = self.controller;
        if !self.controller.is_rkhs() {
            scenario.rkhs.growth.enabled = false;
        }
        if !self.controller.is_adaptive() {
            scenario.inner_loop.rkhs.enabled = false;
        }
        Ok(scenario)
    }
}

/// Names a run of the comparison: the focus and the UI refer to runs by it.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(from = "IdRepr", into = "IdRepr")]
pub struct RunId(String);

impl RunId {
    /// The id of [`RunSpec::plain`] of `controller`.
    pub fn of(controller: ControllerKind) -> Self {
        Self(controller.as_str().to_owned())
    }

    /// The id as text.
    pub fn as_str(&self) -> &str {
        &self.0
    }

    /// The controller whose plain run has this id, if any.
    pub fn controller(&self) -> Option<ControllerKind> {
        ControllerKind::ALL
            .into_iter()
            .find(|k| k.as_str() == self.0)
    }
}

impl fmt::Display for RunId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

/// One run: what it is and its simulation.
#[derive(Debug, Clone)]
pub struct Run {
    /// What the run flies (its controller becomes `rkhs_custom` when a centre is dragged).
    pub spec: RunSpec,
    /// The simulation.
    pub sim: Simulation,
}

impl Run {
    /// The controller.
    pub fn kind(&self) -> ControllerKind {
        self.spec.controller
    }

    /// The run's id.
    pub fn id(&self) -> RunId {
        self.spec.id()
    }

    /// Whether the run has the id `id`.
    pub fn has_id(&self, id: &RunId) -> bool {
        self.spec.has_id(id)
    }
}

/// How a [`RunSpec`] is written: the bare controller for a plain run, else every field.
#[derive(Clone, Serialize, Deserialize)]
#[serde(untagged)]
enum SpecRepr {
    Plain(ControllerKind),
    Full {
        controller: ControllerKind,
        #[serde(default)]
        overrides: Map<String, Value>,
        #[serde(default)]
        label: String,
    },
}

impl From<SpecRepr> for RunSpec {
    fn from(repr: SpecRepr) -> Self {
        match repr {
            SpecRepr::Plain(controller) => Self::plain(controller),
            SpecRepr::Full {
                controller,
                overrides,
                label,
            } => Self {
                controller,
                overrides,
                label,
            },
        }
    }
}

impl From<RunSpec> for SpecRepr {
    fn from(spec: RunSpec) -> Self {
        if spec.is_plain() {
            Self::Plain(spec.controller)
        } else {
            Self::Full {
                controller: spec.controller,
                overrides: spec.overrides,
                label: spec.label,
            }
        }
    }
}

/// How a [`RunId`] is written: a plain run's id as the controller (an identifier in RON, as the
/// focus was saved before run ids existed), any other as its text.
#[derive(Clone, Serialize, Deserialize)]
#[serde(untagged)]
enum IdRepr {
    Controller(ControllerKind),
    Label(String),
}

impl From<IdRepr> for RunId {
    fn from(repr: IdRepr) -> Self {
        match repr {
            IdRepr::Controller(kind) => Self::of(kind),
            IdRepr::Label(label) => Self(label),
        }
    }
}

impl From<RunId> for IdRepr {
    fn from(id: RunId) -> Self {
        match id.controller() {
            Some(kind) => Self::Controller(kind),
            None => Self::Label(id.0),
        }
    }
}
