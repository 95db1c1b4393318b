//! A wall's `dynamics`, checked: a mesh wall without a prescribed motion, mass properties
//! from its closed mesh or given, a joint of one kind with its limits, spring and motor.

use crate::dynamics::bodies::mesh_mass;
use crate::geometry::mesh::TriMeshData;
use crate::math::Vec3;
use crate::model::{BodyMass, Dynamics, JointSpec, Motor, WallShape};

use super::ScenarioError;
use super::file::WallSpec;
use super::file_bodies::{DynamicsSpec, JointFileSpec, MotorSpec};
use super::validate::{Ctx, given, num, quoted_list};

type Result<T> = std::result::Result<T, ScenarioError>;

/// The body of wall `w` (`base`: its field path), of `shape` and the material's density.
pub(crate) fn dynamics(
    cx: &Ctx,
    base: &str,
    w: &WallSpec,
    shape: &WallShape,
    material_density: f64,
    earlier: &[crate::model::Wall],
) -> Result<Dynamics> {
    let d = w.dynamics.as_ref().expect("a body");
    let field = format!("{base}.dynamics");
    let WallShape::Mesh { mesh, .. } = shape else {
        return Err(cx.invalid(
            &field,
            "is given to a wall that is not a mesh",
            "a body is a mesh wall: \"mesh\": {\"generate\": {\"kind\": \"ball\"}} (or \
             \"block\", \"rod\") makes one of an analytic shape",
        ));
    };
    if w.motion.is_some() {
        return Err(cx.invalid(
            &field,
            "is given with \"motion\"",
            "a body moves as the grains and its joint push it: give \"motion\" (prescribed) \
             or \"dynamics\", not both (a motor on a joint drives a body)",
        ));
    }
    if w.removed_at_s.is_some() {
        return Err(cx.invalid(
            &field,
            "is given with \"removed_at_s\"",
            "a body stays for the whole run: leave out removed_at_s",
        ));
    }
    let mass = mass(cx, &field, d, mesh, material_density)?;
    let joint = match (d.kind.as_str(), &d.joint) {
        ("free", None) => JointSpec::Free,
        ("joint", Some(j)) => joint(cx, &format!("{field}.joint"), j)?,
        ("free", Some(_)) => {
            return Err(cx.invalid(
                format!("{field}.joint"),
                "is given to a free body",
                "use \"kind\": \"joint\" for a jointed body, or leave out joint",
            ));
        }
        ("joint", None) => {
            return Err(cx.invalid(
                format!("{field}.joint"),
                "is missing",
                "give {\"revolute\": …}, {\"prismatic\": …} or {\"fixed\": {}}",
            ));
        }
        (other, _) => {
            return Err(cx.invalid(
                format!("{field}.kind"),
                format!("= \"{other}\" is not a kind of body"),
                "use \"free\" or \"joint\"",
            ));
        }
    };
    let finite = |f: &str, v: [f64; 3]| {
        if v.iter().all(|x| x.is_finite()) {
            Ok(Vec3::from_array(v))
        } else {
            Err(cx.invalid(
                format!("{field}.{f}"),
                "is not finite",
                "give three numbers",
            ))
        }
    };
    Ok(Dynamics {
        mass,
        velocity: finite("velocity_m_s", d.velocity_m_s)?,
        spin: finite("angular_velocity_rad_s", d.angular_velocity_rad_s)?,
        gravity: d.gravity,
        joint,
        motor_start_s: motor_start(cx, &field, d)?,
        joint_to: joint_to(cx, &field, d, earlier)?,
    })
}

/// The body's mass properties: from the closed mesh and a density, or given.
fn mass(
    cx: &Ctx,
    field: &str,
    d: &DynamicsSpec,
    mesh: &TriMeshData,
    material_density: f64,
) -> Result<BodyMass> {
    let from_mesh = |rho: f64, f: String| {
        mesh_mass(mesh, rho).map_err(|e| {
            cx.invalid(
                f,
                e.to_string(),
                "close the mesh, or give mass_kg, inertia_kg_m2 and centre_of_mass_m",
            )
        })
    };
    let Some(m) = d.mass_kg else {
        if d.inertia_kg_m2.is_some() || d.centre_of_mass_m.is_some() {
            return Err(cx.invalid(
                format!("{field}.mass_kg"),
                "is missing where inertia_kg_m2 or centre_of_mass_m is given",
                "give mass_kg with them, or leave them out (a density makes all three)",
            ));
        }
        let (rho, f) = match d.density_kg_m3 {
            Some(r) => (r, format!("{field}.density_kg_m3")),
            None => (material_density, field.to_string()),
        };
        return from_mesh(rho, f);
    };
    if d.density_kg_m3.is_some() {
        return Err(cx.invalid(
            format!("{field}.density_kg_m3"),
            "is given with mass_kg",
            "give a density (mass properties from the mesh) or mass_kg with inertia_kg_m2",
        ));
    }
    let m = cx.positive(&format!("{field}.mass_kg"), m, "a body's mass")?;
    let Some(i) = d.inertia_kg_m2 else {
        return Err(cx.invalid(
            format!("{field}.inertia_kg_m2"),
            "is missing where mass_kg is given",
            "give the principal moments about the centre of mass along x, y, z (kg m²)",
        ));
    };
    for (k, v) in i.iter().enumerate() {
        cx.positive(
            &format!("{field}.inertia_kg_m2[{k}]"),
            *v,
            "a moment of inertia",
        )?;
    }
    let com = match d.centre_of_mass_m {
        Some(c) if c.iter().all(|x| x.is_finite()) => Vec3::from_array(c),
        Some(_) => {
            return Err(cx.invalid(
                format!("{field}.centre_of_mass_m"),
                "is not finite",
                "give three numbers (m)",
            ));
        }
        None => from_mesh(1.0, format!("{field}.centre_of_mass_m"))?.com_m,
    };
    Ok(BodyMass {
        mass_kg: m,
        com_m: com,
        inertia_kg_m2: [[i[0], 0.0, 0.0], [0.0, i[1], 0.0], [0.0, 0.0, i[2]]],
    })
}

/// The joint: one kind, a direction, ordered limits, a spring and a motor that fit it.
fn joint(cx: &Ctx, field: &str, j: &JointFileSpec) -> Result<JointSpec> {
    let given = given(&[
        ("revolute", j.revolute.is_some()),
        ("prismatic", j.prismatic.is_some()),
        ("fixed", j.fixed.is_some()),
    ]);
    if given.len() != 1 {
        return Err(cx.invalid(
            field,
            format!("has {} joints ({})", given.len(), quoted_list(&given)),
            "give exactly one of \"revolute\", \"prismatic\" or \"fixed\"",
        ));
    }
    let limits = |f: String, l: Option<[f64; 2]>, scale: f64| match l {
        Some([a, b]) if a.is_finite() && b.is_finite() && a < b => Ok(Some([a * scale, b * scale])),
        Some([a, b]) => Err(cx.invalid(
            f,
            format!("= [{}, {}] is not a range", num(a), num(b)),
            "give [lower, upper] with lower < upper",
        )),
        None => Ok(None),
    };
    if let Some(r) = &j.revolute {
        let spring = match &r.spring {
            Some(s) => Some((
                cx.non_negative(
                    &format!("{field}.revolute.spring.stiffness_n_m_rad"),
                    s.stiffness_n_m_rad,
                    "a stiffness",
                )?,
                cx.non_negative(
                    &format!("{field}.revolute.spring.damping_n_m_s_rad"),
                    s.damping_n_m_s_rad,
                    "a damping",
                )?,
                s.rest_deg.to_radians(),
            )),
            None => None,
        };
        let motor = motor(
            cx,
            &format!("{field}.revolute.motor"),
            r.motor.as_ref(),
            true,
        )?;
        exclusive(cx, field, spring.is_some(), motor)?;
        return Ok(JointSpec::Revolute {
            point_m: Vec3::from_array(r.point_m),
            axis: cx.direction(&format!("{field}.revolute.axis"), r.axis)?,
            limits: limits(
                format!("{field}.revolute.limits_deg"),
                r.limits_deg,
                1f64.to_radians(),
            )?,
            spring,
            motor,
        });
    }
    if let Some(p) = &j.prismatic {
        let spring = match &p.spring {
            Some(s) => Some((
                cx.non_negative(
                    &format!("{field}.prismatic.spring.stiffness_n_m"),
                    s.stiffness_n_m,
                    "a stiffness",
                )?,
                cx.non_negative(
                    &format!("{field}.prismatic.spring.damping_n_s_m"),
                    s.damping_n_s_m,
                    "a damping",
                )?,
                s.rest_m,
            )),
            None => None,
        };
        let motor = motor(
            cx,
            &format!("{field}.prismatic.motor"),
            p.motor.as_ref(),
            false,
        )?;
        exclusive(cx, field, spring.is_some(), motor)?;
        return Ok(JointSpec::Prismatic {
            axis: cx.direction(&format!("{field}.prismatic.axis"), p.axis)?,
            limits: limits(format!("{field}.prismatic.limits_m"), p.limits_m, 1.0)?,
            spring,
            motor,
        });
    }
    Ok(JointSpec::Fixed)
}

/// A joint axis carries one drive: a spring and a speed motor both set its motor.
fn exclusive(cx: &Ctx, field: &str, spring: bool, motor: Option<Motor>) -> Result<()> {
    if spring && matches!(motor, Some(Motor::Speed { .. })) {
        return Err(cx.invalid(
            field,
            "has both a spring and a speed motor on its axis",
            "give one of them (a prescribed torque or force may go with a spring)",
        ));
    }
    Ok(())
}

/// A motor of a revolute (`angular`) or prismatic joint.
fn motor(cx: &Ctx, field: &str, m: Option<&MotorSpec>, angular: bool) -> Result<Option<Motor>> {
    let Some(m) = m else {
        return Ok(None);
    };
    let (speed, max, load, names) = if angular {
        let speed = match (m.rpm, m.omega_rad_s) {
            (Some(r), None) => Some(r * std::f64::consts::TAU / 60.0),
            (None, w) => w,
            (Some(_), Some(_)) => {
                return Err(cx.invalid(field, "gives both rpm and omega_rad_s", "give one"));
            }
        };
        let wrong = m.speed_m_s.is_some() || m.max_force_n.is_some() || m.force_n.is_some();
        (
            speed,
            m.max_torque_n_m,
            m.torque_n_m,
            (
                wrong,
                "rpm or omega_rad_s with max_torque_n_m, or torque_n_m",
            ),
        )
    } else {
        let wrong = m.rpm.is_some()
            || m.omega_rad_s.is_some()
            || m.max_torque_n_m.is_some()
            || m.torque_n_m.is_some();
        (
            m.speed_m_s,
            m.max_force_n,
            m.force_n,
            (wrong, "speed_m_s with max_force_n, or force_n"),
        )
    };
    let fix = format!("a motor on this joint takes {}", names.1);
    if names.0 {
        return Err(cx.invalid(field, "has fields of the other kind of joint", fix));
    }
    let finite = |v: f64| {
        if v.is_finite() {
            Ok(v)
        } else {
            Err(cx.invalid(
                field,
                format!("has {} where a number is due", num(v)),
                fix.clone(),
            ))
        }
    };
    match (speed, max, load) {
        (Some(s), Some(mx), None) => Ok(Some(Motor::Speed {
            target: finite(s)?,
            max: cx.positive(
                &format!(
                    "{field}.{}",
                    if angular {
                        "max_torque_n_m"
                    } else {
                        "max_force_n"
                    }
                ),
                mx,
                "the motor's largest torque or force",
            )?,
        })),
        (None, None, Some(t)) => Ok(Some(Motor::Torque(finite(t)?))),
        _ => Err(cx.invalid(
            field,
            "is not a target speed with a bound, nor a prescribed load",
            fix,
        )),
    }
}

/// The motor's start time (0 without a motor).
fn motor_start(cx: &Ctx, field: &str, d: &DynamicsSpec) -> Result<f64> {
    let j = d.joint.as_ref();
    let (m, f) = match (
        j.and_then(|j| j.revolute.as_ref()),
        j.and_then(|j| j.prismatic.as_ref()),
    ) {
        (Some(r), _) => (r.motor.as_ref(), "revolute"),
        (None, Some(p)) => (p.motor.as_ref(), "prismatic"),
        _ => (None, ""),
    };
    match m {
        Some(m) => cx.non_negative(
            &format!("{field}.joint.{f}.motor.start_s"),
            m.start_s,
            "the motor's start time",
        ),
        None => Ok(0.0),
    }
}

/// Every body at least as heavy as the heaviest grain, in translation and in turning at
/// its farthest point (I / r² there): the time step is chosen for the grains' contacts,
/// whose limit is set by their mass against the stiffness; a contact with a lighter body
/// would oscillate faster than that step can follow (the explicit coupling is stable for
/// the grains' step only while the body is the heavier partner).
pub(crate) fn heavier_than_grains(
    cx: &Ctx,
    specs: &[WallSpec],
    walls: &[crate::model::Wall],
    grains: &crate::model::GrainSet,
    materials: &[crate::model::Material],
) -> Result<()> {
    let heaviest = (0..grains.len())
        .map(|i| {
            let r = grains.radius[i];
            materials[grains.material[i] as usize].density_kg_m3 * 4.0 / 3.0
                * std::f64::consts::PI
                * r
                * r
                * r
        })
        .fold(0.0, f64::max);
    for w in walls {
        let (Some(d), WallShape::Mesh { mesh, .. }) = (&w.dynamics, &w.shape) else {
            continue;
        };
        let k = specs.iter().position(|s| s.name == w.name).unwrap_or(0);
        let reach = mesh
            .vertices
            .iter()
            .map(|v| (*v - d.mass.com_m).length())
            .fold(0.0, f64::max);
        let i = &d.mass.inertia_kg_m2;
        let smallest = i[0][0].min(i[1][1]).min(i[2][2]);
        let turning = if reach > 0.0 {
            smallest / (reach * reach)
        } else {
            f64::INFINITY
        };
        let m = d.mass.mass_kg.min(turning);
        if m < heaviest {
            return Err(cx.invalid(
                format!("walls[{k}].dynamics"),
                format!(
                    "makes a body lighter than a grain: {} kg in {} (its mass, or its \
                     smallest moment of inertia over its reach squared), the heaviest grain {} kg",
                    num(m),
                    if m == d.mass.mass_kg {
                        "translation"
                    } else {
                        "turning"
                    },
                    num(heaviest)
                ),
                "make the body heavier (density_kg_m3, mass_kg, inertia_kg_m2): the time step \
                 is set by the grains and holds only bodies heavier than them",
            ));
        }
    }
    Ok(())
}

/// The earlier body a joint holds this one to, by its wall's name.
fn joint_to(
    cx: &Ctx,
    field: &str,
    d: &DynamicsSpec,
    earlier: &[crate::model::Wall],
) -> Result<Option<usize>> {
    let Some(j) = d.joint.as_ref() else {
        return Ok(None);
    };
    let (to, kind) = match (&j.revolute, &j.prismatic, &j.fixed) {
        (Some(r), _, _) => (&r.to, "revolute"),
        (_, Some(p), _) => (&p.to, "prismatic"),
        (_, _, Some(f)) => (&f.to, "fixed"),
        _ => return Ok(None),
    };
    let Some(name) = to else {
        return Ok(None);
    };
    match earlier.iter().position(|w| &w.name == name) {
        Some(k) if earlier[k].dynamics.is_some() => Ok(Some(k)),
        found => {
            let bodies: Vec<&str> = earlier
                .iter()
                .filter(|w| w.dynamics.is_some())
                .map(|w| w.name.as_str())
                .collect();
            Err(cx.invalid(
                format!("{field}.joint.{kind}.to"),
                format!(
                    "= \"{name}\" is {}",
                    if found.is_some() { "a wall that is not a body" } else { "not a body above this wall" }
                ),
                if bodies.is_empty() {
                    "a joint holds a body to the world or to a body listed before it in walls; none is: leave out \"to\"".to_string()
                } else {
                    format!("name one of the bodies before it: {}", quoted_list(&bodies))
                },
            ))
        }
    }
}
