//! Rigid bodies moved by Rapier's dynamics: mass properties from a closed mesh, and a
//! world of bodies and joints of their own (revolute and prismatic joints to the world,
//! springs, motors), stepped with external loads; body–body and body–wall contacts by
//! Rapier's rigid solver with mixdem's materials set through a contact hook.
//!
//! The world holds only bodies: grains are never in it, so Rapier's solver never sees a
//! grain contact. The loads a caller applies are reset every step (Rapier's user forces
//! would persist). This is the body side of grain–body coupling, validated on its own
//! against closed forms (`tests` of each file); `run::bodies` couples it to the grains.

mod contacts;
mod mass;
mod world;

pub use crate::model::{BodyMass, JointSpec, Motor};
pub use contacts::{PairCoefficients, SLIDING_M_S};
pub use mass::{MassError, mesh_mass};
pub use world::{BodyId, BodyShape, BodyWorld};
