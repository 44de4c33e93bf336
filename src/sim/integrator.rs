//! Classic fixed-step fourth-order Runge–Kutta (SPEC §11).
//!
//! The step is split in two so a caller can read the signals of `k1 = F(t_k, x_k)` before deciding
//! to advance: [`Rk4::prime`] evaluates `k1`, [`Rk4::advance`] completes the step with it. Each
//! step then costs exactly four evaluations, and the first evaluation of the next step doubles as
//! the sample of the new state (SPEC §13).

/// Stage buffers of RK4, allocated once for a state length.
#[derive(Debug, Clone, Default)]
pub struct Rk4 {
    k1: Vec<f64>,
    k2: Vec<f64>,
    k3: Vec<f64>,
    k4: Vec<f64>,
    stage: Vec<f64>,
    previous: Vec<f64>,
}

impl Rk4 {
    /// Buffers for states of length `n`.
    pub fn new(n: usize) -> Self {
        Self {
            k1: vec![0.0; n],
            k2: vec![0.0; n],
            k3: vec![0.0; n],
            k4: vec![0.0; n],
            stage: vec![0.0; n],
            previous: vec![0.0; n],
        }
    }

    /// `k1 = F(t, x)`; returns what `f` returns (the signals at `(t, x)`).
    pub fn prime<S>(
        &mut self,
        t: f64,
        x: &[f64],
        mut f: impl FnMut(f64, &[f64], &mut [f64]) -> S,
    ) -> S {
        if self.k1.len() != x.len() {
            *self = Self::new(x.len());
        }
        f(t, x, &mut self.k1)
    }

    /// Completes step (11.1) from the primed `k1`:
    /// `k2 = F(t + dt/2, x + dt/2 k1)`, `k3 = F(t + dt/2, x + dt/2 k2)`, `k4 = F(t + dt, x + dt k3)`,
    /// `x ← x + (dt/6)(k1 + 2k2 + 2k3 + k4)`. The state before the step stays readable through
    /// [`Rk4::last_state`].
    pub fn advance<S>(
        &mut self,
        t: f64,
        dt: f64,
        x: &mut Vec<f64>,
        mut f: impl FnMut(f64, &[f64], &mut [f64]) -> S,
    ) {
        debug_assert_eq!(self.k1.len(), x.len(), "prime() before advance()");
        let half = 0.5 * dt;
        axpy_into(&mut self.stage, x, half, &self.k1);
        f(t + half, &self.stage, &mut self.k2);
        axpy_into(&mut self.stage, x, half, &self.k2);
        f(t + half, &self.stage, &mut self.k3);
        axpy_into(&mut self.stage, x, dt, &self.k3);
        f(t + dt, &self.stage, &mut self.k4);
        let sixth = dt / 6.0;
        for (i, next) in self.previous.iter_mut().enumerate() {
            *next =
                x[i] + sixth * (self.k1[i] + 2.0 * self.k2[i] + 2.0 * self.k3[i] + self.k4[i]);
        }
        std::mem::swap(x, &mut self.previous);
    }

    /// One whole step; returns what `f` returned for stage 1.
    pub fn step<S>(
        &mut self,
        t: f64,
        dt: f64,
        x: &mut Vec<f64>,
        mut f: impl FnMut(f64, &[f64], &mut [f64]) -> S,
    ) -> S {
        let first = self.prime(t, x, &mut f);
        self.advance(t, dt, x, f);
        first
    }

    /// The state before the last [`Rk4::advance`].
    pub fn last_state(&self) -> &[f64] {
        &self.previous
    }
}

/// `out = x + a·k`.
#[inline]
fn axpy_into(out: &mut [f64], x: &[f64], a: f64, k: &[f64]) {
    for ((o, &xi), &ki) in out.iter_mut().zip(x).zip(k) {
        *o = xi + a * ki;
    }
}
