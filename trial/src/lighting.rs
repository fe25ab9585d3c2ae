//! The scene's lighting as a trial setting (`trial.lighting`): the conditions and the one place
//! that applies them to the simulator's lights.

use anyhow::Result;
use serde::Serialize;
use vfbench_sim::{LightColor, Sim};

/// Lighting conditions: scale factors on the scene's key, fill and head lights. Also a trial
/// setting (`trial.lighting`, read as "nominal", "dim" or "harsh" too).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, serde::Deserialize)]
pub enum Lighting {
    /// The scene as written.
    #[default]
    #[serde(alias = "nominal")]
    Nominal,
    /// Every light at half intensity (a dim room): the housings fall to gray ≈ 105.
    #[serde(alias = "dim")]
    Dim,
    /// Key light × 1.6, no fill, little ambient: hard contrast, bright tops near saturation.
    #[serde(alias = "harsh")]
    Harsh,
}

impl Lighting {
    /// Every lighting, nominal first.
    pub const ALL: [Lighting; 3] = [Lighting::Nominal, Lighting::Dim, Lighting::Harsh];
    fn factors(&self) -> (f32, f32, f32) {
        match self {
            Lighting::Nominal => (1.0, 1.0, 1.0),
            Lighting::Dim => (0.5, 0.5, 0.5),
            Lighting::Harsh => (1.6, 0.0, 0.3),
        }
    }
}

fn scaled(c: &LightColor, f: f32) -> LightColor {
    let s = |v: [f32; 3]| [v[0] * f, v[1] * f, v[2] * f];
    LightColor { ambient: s(c.ambient), diffuse: s(c.diffuse), specular: s(c.specular) }
}

/// The scene's lights with their original colours, to apply a condition and restore.
pub struct Lights {
    key: (vfbench_sim::LightId, LightColor),
    fill: (vfbench_sim::LightId, LightColor),
    head: LightColor,
}

impl Lights {
    /// The scene's lights, resolved once.
    pub fn of(sim: &Sim) -> Result<Lights> {
        let key = sim.light("key")?;
        let fill = sim.light("fill")?;
        Ok(Lights { key: (key, sim.light_color(key)?), fill: (fill, sim.light_color(fill)?), head: sim.headlight_color() })
    }
    /// Sets the lights to `lighting`.
    pub fn apply(&self, sim: &mut Sim, lighting: Lighting) -> Result<()> {
        let (k, f, h) = lighting.factors();
        sim.set_light_color(self.key.0, &scaled(&self.key.1, k))?;
        sim.set_light_color(self.fill.0, &scaled(&self.fill.1, f))?;
        sim.set_headlight_color(&scaled(&self.head, h));
        Ok(())
    }
}
