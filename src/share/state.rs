//! What a link describes ([`LinkState`]: a design, its scene, the view
//! and a pinned design), and the frozen defaults of format version 1.

use crate::design::map::MapOut;
use crate::model::params::{Params, TABLE2};
use crate::model::Scene;
use crate::numerics::solver::{self, Method};

use super::values::MapAxis;

/// Current link format version.
pub const FORMAT_VERSION: u32 = 1;

/// Longest link accepted, characters. Real links are < 300.
pub const MAX_LINK_LEN: usize = 4096;

/// Most `key=value` pairs read from one link.
pub const MAX_PAIRS: usize = 64;

/// View settings that a link carries.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct View {
    /// Upper end of the θ–V plot, kV.
    pub vmax: f64,
    /// Points in the θ–V sweep.
    pub npts: usize,
    /// θ points in the energy plot.
    pub nth: usize,
    /// Solver options.
    pub tol: f64,
    pub method: Method,
    /// The θ–V chart on log–log axes (false: linear).
    pub loglog: bool,
    /// Top of the θ–V chart's θ axis, degrees (None: automatic).
    pub theta_max: Option<f64>,
    /// The parameter the θ–p chart is shown against (None: hidden).
    pub theta_p: Option<&'static str>,
    /// The design map's axes (None: the map is closed), its output and
    /// its cells per axis.
    pub map: Option<[MapAxis; 2]>,
    pub map_out: MapOut,
    pub map_n: usize,
    /// The θ–V chart's zoom/pan window, (V0, V1, θ0, θ1) in kV and
    /// degrees (None: the automatic window).
    pub zoom: Option<[f64; 4]>,
}

impl Default for View {
    fn default() -> Self {
        V1_DEFAULTS.view
    }
}

/// Everything a link describes.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct LinkState {
    pub params: Params,
    pub scene: Scene,
    pub view: View,
    /// The design pinned as A for an A/B comparison (the live design is
    /// B), or None.
    pub pinned: Option<Pinned>,
}

/// A design pinned as A: its parameters and scene (the view is shared
/// with the live design).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Pinned {
    pub params: Params,
    pub scene: Scene,
}

impl Pinned {
    /// The version-1 defaults' design, what `ab=1` alone pins.
    pub const DEFAULT: Pinned = Pinned {
        params: TABLE2,
        scene: Scene::SI,
    };

    /// A state of this design with `view` (and nothing pinned), for the
    /// rules of a design's keys.
    pub fn with_view(&self, view: View) -> LinkState {
        LinkState {
            params: self.params,
            scene: self.scene,
            view,
            pinned: None,
        }
    }

    /// Pins the design of `s`.
    pub fn of(s: &LinkState) -> Self {
        Pinned {
            params: s.params,
            scene: s.scene,
        }
    }
}

impl Default for LinkState {
    fn default() -> Self {
        V1_DEFAULTS
    }
}

/// The defaults of format version 1. Frozen: change defaults by adding a
/// version, never by editing these.
pub const V1_DEFAULTS: LinkState = LinkState {
    params: TABLE2,
    // The SI's three terms: what "all effects" meant when ver=1 was frozen.
    scene: Scene::SI,
    view: View {
        vmax: 25.0,
        npts: 301,
        nth: 401,
        tol: 1e-12,
        method: Method::Newton,
        loglog: false,
        theta_max: None,
        theta_p: None,
        map: None,
        map_out: MapOut::ThetaDeg,
        map_n: 100,
        zoom: None,
    },
    pinned: None,
};

impl LinkState {
    /// Solver options from the view settings.
    pub fn solver_options(&self) -> solver::Options {
        solver::Options {
            tol: self.view.tol,
            method: self.view.method,
            ..solver::Options::default()
        }
    }
}
