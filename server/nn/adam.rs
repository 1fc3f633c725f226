//! The Adam optimiser.

use super::{Dense, Mlp};

/// The Adam optimiser (Kingma & Ba), with optional global gradient-norm clipping.
#[derive(Debug, Clone)]
pub struct Adam {
    pub lr: f32,
    pub beta1: f32,
    pub beta2: f32,
    pub eps: f32,
    pub clip_norm: Option<f32>,
    t: i32,
    m: Mlp,
    v: Mlp,
}

impl Adam {
    pub fn new(net: &Mlp, lr: f32, clip_norm: Option<f32>) -> Self {
        Adam {
            lr,
            beta1: 0.9,
            beta2: 0.999,
            eps: 1e-8,
            clip_norm,
            t: 0,
            m: net.zeros_like(),
            v: net.zeros_like(),
        }
    }

    /// Applies one update of `grads` to `net`; returns the gradient norm before clipping.
    pub fn step(&mut self, net: &mut Mlp, grads: &[Dense]) -> f32 {
        let norm = grads
            .iter()
            .map(|g| g.w.norm_squared() + g.b.norm_squared())
            .sum::<f32>()
            .sqrt();
        let scale = match self.clip_norm {
            Some(c) if norm > c => c / norm,
            _ => 1.0,
        };
        self.t += 1;
        let (b1, b2) = (self.beta1, self.beta2);
        let c1 = 1.0 - b1.powi(self.t);
        let c2 = 1.0 - b2.powi(self.t);
        let (lr, eps) = (self.lr, self.eps);
        let (inv_c1, inv_c2) = (1.0 / c1, 1.0 / c2);
        // The moments of weights whose gradient is always 0 (inputs that are 0 in every sample,
        // such as absent person slots) decay geometrically into subnormal floats, and x86 takes
        // a ~100-cycle assist on each of those: Adam was 40 % of an update. Flushing them to 0
        // changes nothing measurable (they are below 1.2e-38) and keeps the loop packed.
        let flush = |x: f32| if x.abs() < f32::MIN_POSITIVE { 0.0 } else { x };
        let upd = |p: &mut [f32], g: &[f32], m: &mut [f32], v: &mut [f32]| {
            for (((p, &g), m), v) in p.iter_mut().zip(g).zip(m.iter_mut()).zip(v.iter_mut()) {
                let g = flush(g * scale);
                *m = flush(b1 * *m + (1.0 - b1) * g);
                *v = flush(b2 * *v + (1.0 - b2) * g * g);
                *p -= lr * (*m * inv_c1) / ((*v * inv_c2).sqrt() + eps);
            }
        };
        for (((l, g), m), v) in net
            .layers
            .iter_mut()
            .zip(grads)
            .zip(self.m.layers.iter_mut())
            .zip(self.v.layers.iter_mut())
        {
            upd(
                l.w.as_mut_slice(),
                g.w.as_slice(),
                m.w.as_mut_slice(),
                v.w.as_mut_slice(),
            );
            upd(
                l.b.as_mut_slice(),
                g.b.as_slice(),
                m.b.as_mut_slice(),
                v.b.as_mut_slice(),
            );
        }
        norm
    }
}
