//! The rapier3d-backed multibody integrator of tursiops (adapter crate, behind the
//! facade's `rapier` feature).
//!
//! Status: the crate is in place so that the workspace, its dependency graph and the
//! feature flag are settled; the backend itself (body, head and fins as rigid bodies on
//! multibody joints, per-link hydrodynamic wrenches, added mass) is issue #4 and is not
//! implemented yet. [`available`] says so at run time, and `--integrator rapier` in the
//! CLI reports it as an error rather than silently using another integrator.

/// Whether the rapier backend can run simulations in this build.
#[must_use]
pub fn available() -> bool {
    false
}

/// The version of rapier3d this adapter is built against.
pub const RAPIER_VERSION: &str = "0.36";

#[doc(hidden)]
pub use rapier3d_f64 as rapier;
