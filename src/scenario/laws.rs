//! Contact-law section of a scenario (`contact`): checks of the law constants and the
//! model's [`ContactLaws`].

use crate::model::{ContactLaws, FrictionMode, NormalLawKind, RollingLawKind, TangentialLawKind};

use super::ScenarioError;
use super::file::{ContactSpec, FrictionSpec, NormalLawSpec, RollingLawSpec, TangentialLawSpec};
use super::validate::Ctx;

/// The checked contact laws of `contact`.
pub(crate) fn laws(cx: &Ctx, c: &ContactSpec) -> Result<ContactLaws, ScenarioError> {
    let normal = match &c.normal {
        NormalLawSpec::Linear { stiffness_n_m } => NormalLawKind::Linear {
            stiffness_n_m: cx.positive(
                "contact.normal.stiffness_n_m",
                *stiffness_n_m,
                "the stiffness",
            )?,
        },
        NormalLawSpec::Hertz {} => NormalLawKind::Hertz,
        NormalLawSpec::HertzMindlin {} => NormalLawKind::HertzMindlin,
        NormalLawSpec::WaltonBraun { k_load_n_m } => NormalLawKind::WaltonBraun {
            k_load_n_m: cx.positive(
                "contact.normal.k_load_n_m",
                *k_load_n_m,
                "the loading stiffness",
            )?,
        },
        NormalLawSpec::Generalized { k, alpha, c } => NormalLawKind::Generalized {
            k: cx.positive("contact.normal.k", *k, "k")?,
            alpha: cx.positive("contact.normal.alpha", *alpha, "the exponent alpha")?,
            c: cx.non_negative("contact.normal.c", *c, "the damping c")?,
        },
    };
    let tangential = match &c.tangential {
        TangentialLawSpec::Mindlin {} => TangentialLawKind::Mindlin,
        TangentialLawSpec::None {} => TangentialLawKind::None,
        TangentialLawSpec::Spring { stiffness_n_m } => TangentialLawKind::Spring {
            stiffness_n_m: cx.positive(
                "contact.tangential.stiffness_n_m",
                *stiffness_n_m,
                "the stiffness",
            )?,
        },
        TangentialLawSpec::Generalized { k, beta, c } => TangentialLawKind::Generalized {
            k: cx.positive("contact.tangential.k", *k, "k")?,
            beta: cx.positive("contact.tangential.beta", *beta, "the exponent beta")?,
            c: cx.non_negative("contact.tangential.c", *c, "the damping c")?,
        },
    };
    let friction = match &c.friction {
        FrictionSpec::SlipSpeed { epsilon_m_s } => FrictionMode::SlipSpeed {
            epsilon_m_s: cx.non_negative(
                "contact.friction.epsilon_m_s",
                *epsilon_m_s,
                "the speed threshold",
            )?,
        },
        FrictionSpec::GrainSpeed { epsilon_m_s } => FrictionMode::GrainSpeed {
            epsilon_m_s: cx.non_negative(
                "contact.friction.epsilon_m_s",
                *epsilon_m_s,
                "the speed threshold",
            )?,
        },
    };
    let rolling = match &c.rolling {
        RollingLawSpec::None {} => RollingLawKind::None,
        RollingLawSpec::ConstantTorque {} => RollingLawKind::ConstantTorque,
        RollingLawSpec::SpringDashpot { damping } => RollingLawKind::SpringDashpot {
            damping: cx.non_negative("contact.rolling.damping", *damping, "the damping ratio")?,
        },
    };
    Ok(ContactLaws {
        normal,
        tangential,
        friction,
        rolling,
        clamp_attractive: c.clamp_attractive,
        cohesion: Default::default(),
    })
}
