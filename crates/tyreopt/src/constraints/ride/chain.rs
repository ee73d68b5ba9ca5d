//! A small linear vertical model — diagonal mass matrix, spring–damper elements acting on linear
//! combinations of the degrees of freedom, road inputs under the tyres — and what the ride check
//! needs from it: the seat-acceleration frequency response, the mean-square response to a road
//! PSD by quadrature on a logarithmic grid, and the undamped natural frequencies.
//!
//! Equations of motion (q = DOF displacements, z_r = road height under the first input):
//!
//! ```text
//! M q̈ + C q̇ + K q = Σ_j (k_j q_road,j + c_j q̇_road,j) e_(dof_j),     q_road,j(t) = z_r(t − x_j/v)
//! (−ω² M + iω C + K) Q = Σ_j (k_j + iω c_j) e^(−iω x_j / v) e_(dof_j) · Z_r
//! H(ω) = −ω² Q_out / Z_r                                           [(m/s²)/m]
//! ```
//!
//! The rear-wheel delay x_j/v gives the cross-spectral term of a half-vehicle on one road track
//! (front and rear see the same profile). The complex system is solved per frequency by Gaussian
//! elimination with partial pivoting on a fixed-size stack array (no allocation per frequency).
//!
//! Stability is checked before integrating: the stiffness matrix must be positive definite and
//! every undamped mode must carry modal damping `ζ_i = φ_iᵀCφ_i/(2ω_i)` (mass-normalised φ_i)
//! of at least [`MIN_MODAL_DAMPING_RATIO`]; otherwise the integral would be infinite or not
//! resolvable and an [`Error::Numerical`] is returned. The grid must also resolve the lightest
//! damped mode (step in ln f at most `ζ_min/2`, [`RideGrid::resolves`]); the ride check refines
//! it automatically when it does not ([`RideGrid::refined_for`]).

use num_complex::Complex64;
use std::f64::consts::PI;

use crate::error::{Error, Result, check_non_negative, check_positive};

use super::road::RoadRoughness;
use super::wk::wk_weight;

/// Largest number of degrees of freedom of a [`LinearModel`].
pub const MAX_DOF: usize = 6;
/// Largest number of road inputs (tyre contacts) of a [`LinearModel`].
pub const MAX_INPUTS: usize = 2;
/// Lowest accepted modal damping ratio [-]; lighter modes are reported as undamped.
pub const MIN_MODAL_DAMPING_RATIO: f64 = 1e-3;

#[derive(Debug, Clone, Copy, PartialEq)]
struct RoadInput {
    dof: usize,
    k_n_per_m: f64,
    c_ns_per_m: f64,
    offset_m: f64,
}

/// Linear vertical model with up to [`MAX_DOF`] degrees of freedom (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct LinearModel {
    n: usize,
    mass: [f64; MAX_DOF],
    k: [[f64; MAX_DOF]; MAX_DOF],
    c: [[f64; MAX_DOF]; MAX_DOF],
    inputs: [RoadInput; MAX_INPUTS],
    n_inputs: usize,
    output: usize,
}

/// Undamped modes of a [`LinearModel`].
#[derive(Debug, Clone, PartialEq)]
pub struct Modes {
    /// Natural frequencies \[Hz\], ascending.
    pub natural_frequencies_hz: Vec<f64>,
    /// Modal damping ratios [-] in the same order (`φᵀCφ/(2ω)`, mass-normalised φ; exact for
    /// proportional damping, an estimate otherwise).
    pub damping_ratios: Vec<f64>,
}

impl LinearModel {
    /// A model with the given masses (or pitch inertias) [kg or kg·m²], each finite and > 0;
    /// 1 to [`MAX_DOF`] of them. `names[i]` is used in error messages. Output DOF 0.
    pub fn new(masses: &[f64], names: &[&str]) -> Result<Self> {
        if masses.is_empty() || masses.len() > MAX_DOF {
            return Err(Error::invalid(
                "ride.model",
                format!(
                    "needs 1 to {MAX_DOF} degrees of freedom, got {}",
                    masses.len()
                ),
            ));
        }
        let mut mass = [0.0; MAX_DOF];
        for (i, &m) in masses.iter().enumerate() {
            check_positive(names.get(i).copied().unwrap_or("ride.mass"), m)?;
            mass[i] = m;
        }
        Ok(Self {
            n: masses.len(),
            mass,
            k: [[0.0; MAX_DOF]; MAX_DOF],
            c: [[0.0; MAX_DOF]; MAX_DOF],
            inputs: [RoadInput {
                dof: 0,
                k_n_per_m: 0.0,
                c_ns_per_m: 0.0,
                offset_m: 0.0,
            }; MAX_INPUTS],
            n_inputs: 0,
            output: 0,
        })
    }

    /// Number of degrees of freedom.
    pub fn dof(&self) -> usize {
        self.n
    }

    fn check_dof(&self, i: usize) -> Result<()> {
        if i < self.n {
            Ok(())
        } else {
            Err(Error::invalid(
                "ride.model",
                format!(
                    "degree of freedom {i} does not exist (model has {})",
                    self.n
                ),
            ))
        }
    }

    /// Add a spring–damper whose deflection is `Σ g_i·q_i` (`terms` = (dof, g_i)): adds
    /// `k·g·gᵀ` to K and `c·g·gᵀ` to C. `k_n_per_m` > 0 and `c_ns_per_m` >= 0, named by `name`
    /// in errors (the `.k`/`.c` suffix is the caller's field).
    pub fn add_element(
        &mut self,
        terms: &[(usize, f64)],
        k_n_per_m: f64,
        c_ns_per_m: f64,
        k_field: &str,
        c_field: &str,
    ) -> Result<()> {
        check_positive(k_field, k_n_per_m)?;
        check_non_negative(c_field, c_ns_per_m)?;
        for &(i, g) in terms {
            self.check_dof(i)?;
            if !g.is_finite() {
                return Err(Error::invalid("ride.model", "non-finite element geometry"));
            }
        }
        for &(i, gi) in terms {
            for &(j, gj) in terms {
                self.k[i][j] += k_n_per_m * gi * gj;
                self.c[i][j] += c_ns_per_m * gi * gj;
            }
        }
        Ok(())
    }

    /// Spring–damper between DOF `i` and DOF `j` (deflection q_i − q_j).
    pub fn connect(
        &mut self,
        i: usize,
        j: usize,
        k_n_per_m: f64,
        c_ns_per_m: f64,
        k_field: &str,
        c_field: &str,
    ) -> Result<()> {
        self.add_element(
            &[(i, 1.0), (j, -1.0)],
            k_n_per_m,
            c_ns_per_m,
            k_field,
            c_field,
        )
    }

    /// Road input at DOF `dof` through a tyre spring (`k_n_per_m` > 0) and damper
    /// (`c_ns_per_m` >= 0), all tyres of the axle together, `offset_m` >= 0 behind the first
    /// contact (delay offset/v).
    pub fn road_input(
        &mut self,
        dof: usize,
        k_n_per_m: f64,
        c_ns_per_m: f64,
        offset_m: f64,
        k_field: &str,
        c_field: &str,
    ) -> Result<()> {
        self.check_dof(dof)?;
        check_positive(k_field, k_n_per_m)?;
        check_non_negative(c_field, c_ns_per_m)?;
        check_non_negative("ride.input_offset_m", offset_m)?;
        if self.n_inputs == MAX_INPUTS {
            return Err(Error::invalid(
                "ride.model",
                format!("at most {MAX_INPUTS} road inputs"),
            ));
        }
        self.k[dof][dof] += k_n_per_m;
        self.c[dof][dof] += c_ns_per_m;
        self.inputs[self.n_inputs] = RoadInput {
            dof,
            k_n_per_m,
            c_ns_per_m,
            offset_m,
        };
        self.n_inputs += 1;
        Ok(())
    }

    /// Choose the output DOF (the seat).
    pub fn set_output(&mut self, dof: usize) -> Result<()> {
        self.check_dof(dof)?;
        self.output = dof;
        Ok(())
    }

    /// Whether any road input is delayed (then the response depends on speed beyond the PSD).
    pub fn has_delays(&self) -> bool {
        self.inputs[..self.n_inputs]
            .iter()
            .any(|r| r.offset_m > 0.0)
    }

    /// Acceleration transfer of the output DOF, `H = −ω²·Q_out/Z_r` [(m/s²)/m], at angular
    /// frequency `omega_rad_s` > 0 and speed `speed_mps` > 0 (speed only sets the delays).
    pub fn acceleration_transfer(&self, omega_rad_s: f64, speed_mps: f64) -> Result<Complex64> {
        // Dispatch to a fixed size so the elimination loops are unrolled by the compiler.
        match self.n {
            1 => self.transfer_n::<1>(omega_rad_s, speed_mps),
            2 => self.transfer_n::<2>(omega_rad_s, speed_mps),
            3 => self.transfer_n::<3>(omega_rad_s, speed_mps),
            4 => self.transfer_n::<4>(omega_rad_s, speed_mps),
            5 => self.transfer_n::<5>(omega_rad_s, speed_mps),
            _ => self.transfer_n::<MAX_DOF>(omega_rad_s, speed_mps),
        }
    }

    fn transfer_n<const N: usize>(&self, omega_rad_s: f64, speed_mps: f64) -> Result<Complex64> {
        debug_assert_eq!(N, self.n);
        let mut a = [[Complex64::new(0.0, 0.0); N]; N];
        let mut rhs = [Complex64::new(0.0, 0.0); N];
        let w2 = omega_rad_s * omega_rad_s;
        let mut scale = 0.0f64;
        for i in 0..N {
            for j in 0..N {
                let re = self.k[i][j] - if i == j { w2 * self.mass[i] } else { 0.0 };
                let im = omega_rad_s * self.c[i][j];
                a[i][j] = Complex64::new(re, im);
                scale = scale.max(re.abs() + im.abs());
            }
        }
        for inp in &self.inputs[..self.n_inputs] {
            let mut f = Complex64::new(inp.k_n_per_m, omega_rad_s * inp.c_ns_per_m);
            if inp.offset_m > 0.0 {
                f *= Complex64::from_polar(1.0, -omega_rad_s * inp.offset_m / speed_mps);
            }
            rhs[inp.dof] += f;
        }
        solve_in_place(&mut a, &mut rhs, scale)?;
        Ok(rhs[self.output] * (-w2))
    }

    /// Undamped natural frequencies and modal damping ratios. Errors: a stiffness matrix that is
    /// not positive definite (no spring path to the road for some DOF) → [`Error::Numerical`].
    pub fn modes(&self) -> Result<Modes> {
        let n = self.n;
        // A = M^-1/2 K M^-1/2 (symmetric), eigenvectors u, φ = M^-1/2 u.
        let mut a = [[0.0; MAX_DOF]; MAX_DOF];
        let mut s = [0.0; MAX_DOF];
        for i in 0..n {
            s[i] = 1.0 / self.mass[i].sqrt();
        }
        for i in 0..n {
            for j in 0..n {
                a[i][j] = self.k[i][j] * s[i] * s[j];
            }
        }
        let (lambda, v) = jacobi_eigen(a, n);
        let lmax = lambda[..n].iter().copied().fold(0.0, f64::max);
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&x, &y| lambda[x].total_cmp(&lambda[y]));
        let mut freqs = Vec::with_capacity(n);
        let mut zetas = Vec::with_capacity(n);
        for &m in &order {
            let l = lambda[m];
            if !(l.is_finite() && l > 1e-12 * lmax && lmax > 0.0) {
                return Err(Error::Numerical(format!(
                    "ride model: stiffness matrix is not positive definite (eigenvalue {l:e} of \
                     M^-1/2 K M^-1/2); every mass needs a spring path to the road"
                )));
            }
            let omega = l.sqrt();
            let mut phi = [0.0; MAX_DOF];
            for i in 0..n {
                phi[i] = v[i][m] * s[i];
            }
            let mut ctc = 0.0;
            for i in 0..n {
                for j in 0..n {
                    ctc += phi[i] * self.c[i][j] * phi[j];
                }
            }
            freqs.push(omega / (2.0 * PI));
            zetas.push(ctc / (2.0 * omega));
        }
        Ok(Modes {
            natural_frequencies_hz: freqs,
            damping_ratios: zetas,
        })
    }

    /// Check that the model is stable and every mode is damped (see the module docs); returns
    /// the modes.
    pub fn checked_modes(&self) -> Result<Modes> {
        let modes = self.modes()?;
        for (f, z) in modes
            .natural_frequencies_hz
            .iter()
            .zip(&modes.damping_ratios)
        {
            if !(z.is_finite() && *z >= MIN_MODAL_DAMPING_RATIO) {
                return Err(Error::Numerical(format!(
                    "ride model: the mode at {f:.3} Hz is undamped (modal damping ratio {z:.2e} < \
                     {MIN_MODAL_DAMPING_RATIO}); its resonance makes the r.m.s. integral unbounded"
                )));
            }
        }
        if self.n_inputs == 0 {
            return Err(Error::invalid("ride.model", "has no road input"));
        }
        Ok(modes)
    }

    /// Mean-square output acceleration [(m/s²)²] on `road` at `speed_mps` > 0:
    /// `∫ |H(f)|²·W(f)²·G(f) df` over the grid's band, with `W = Wk` if `weighted`, else 1.
    /// Does not run the stability check (call [`LinearModel::checked_modes`] first).
    pub fn mean_square(
        &self,
        grid: &RideGrid,
        road: &RoadRoughness,
        speed_mps: f64,
        weighted: bool,
    ) -> Result<f64> {
        // a chain model is solved by elimination down the chain, anything else (or a tiny
        // pivot) by the pivoted dense solve
        let chain = self.chain();
        let nf = grid.f_hz.len();
        // A chain is solved four frequencies at a time (independent solves side by side, so
        // their serial eliminations overlap; the same operations per frequency, so the same
        // values as one at a time); the rest, and a block with a tiny pivot, one at a time.
        let mut h_blk = [None; 4];
        let mut sum = 0.0;
        for i in 0..nf {
            let f = grid.f_hz[i];
            let w = 2.0 * PI * f;
            if i % 4 == 0 {
                h_blk = match (&chain, grid.f_hz.get(i..i + 4)) {
                    (Some(ch), Some(fs)) => {
                        let ws = [0, 1, 2, 3].map(|k| 2.0 * PI * fs[k]);
                        self.chain_response4(ch, ws)
                            .map_or([None; 4], |x| x.map(Some))
                    }
                    _ => [None; 4],
                };
            }
            let cached = h_blk[i % 4];
            let h =
                match cached.or_else(|| chain.as_ref().and_then(|ch| self.chain_response(ch, w))) {
                    Some(x) => x * (-(w * w)),
                    None => self.acceleration_transfer(w, speed_mps)?,
                };
            let w2 = if weighted { grid.wk2[i] } else { 1.0 };
            sum += grid.weight[i] * h.norm_sqr() * w2 * road.temporal_psd_m2_per_hz(f, speed_mps);
        }
        if sum.is_finite() {
            Ok(sum)
        } else {
            Err(Error::Numerical(
                "ride model: non-finite r.m.s. integral".into(),
            ))
        }
    }
}

/// A chain model (K and C tridiagonal: every element joins neighbouring DOFs, as in the
/// quarter truck) with one undelayed road input: its dynamic stiffness is tridiagonal, so each
/// frequency is solved by elimination down the chain in O(n) instead of a pivoted dense solve.
#[derive(Debug, Clone, Copy)]
struct Chain {
    input: RoadInput,
}

impl LinearModel {
    fn chain(&self) -> Option<Chain> {
        if self.n_inputs != 1 || self.inputs[0].offset_m != 0.0 {
            return None;
        }
        for i in 0..self.n {
            for j in 0..self.n {
                let outside = i.abs_diff(j) > 1 && (self.k[i][j] != 0.0 || self.c[i][j] != 0.0);
                if outside || self.k[i][j] != self.k[j][i] || self.c[i][j] != self.c[j][i] {
                    return None;
                }
            }
        }
        Some(Chain {
            input: self.inputs[0],
        })
    }

    /// Output displacement per road height at angular frequency `w` for a [`Chain`]:
    /// elimination down the chain without pivoting (the dynamic stiffness of a damped chain
    /// keeps its pivots well away from zero); `None` if a pivot is tiny, and then the caller
    /// uses the pivoted dense solve.
    #[inline]
    fn chain_response(&self, ch: &Chain, w: f64) -> Option<Complex64> {
        let n = self.n;
        let w2 = w * w;
        let mut scale = 0.0f64;
        let mut d = [Complex64::new(0.0, 0.0); MAX_DOF];
        let mut e = [Complex64::new(0.0, 0.0); MAX_DOF];
        for i in 0..n {
            let re = self.k[i][i] - w2 * self.mass[i];
            let im = w * self.c[i][i];
            d[i] = Complex64::new(re, im);
            scale = scale.max(re.abs() + im.abs());
            if i + 1 < n {
                let (re, im) = (self.k[i][i + 1], w * self.c[i][i + 1]);
                e[i] = Complex64::new(re, im);
                scale = scale.max(re.abs() + im.abs());
            }
        }
        let tiny = 1e-13 * scale;
        let mut b = [Complex64::new(0.0, 0.0); MAX_DOF];
        b[ch.input.dof] = Complex64::new(ch.input.k_n_per_m, w * ch.input.c_ns_per_m);
        // Forward: p_k = d_k − e_(k−1)²/p_(k−1) (symmetric), y_k = b_k − e_(k−1)·y_(k−1)/p_(k−1).
        let mut inv_p = [Complex64::new(0.0, 0.0); MAX_DOF];
        let mut p = d[0];
        for k in 0..n {
            if k > 0 {
                let l = e[k - 1] * inv_p[k - 1];
                p = d[k] - l * e[k - 1];
                b[k] -= l * b[k - 1];
            }
            let m2 = p.norm_sqr();
            // a tiny or NaN pivot (|p| <= tiny, compared squared): let the pivoted solve decide
            if m2.partial_cmp(&(tiny * tiny)) != Some(std::cmp::Ordering::Greater) {
                return None;
            }
            inv_p[k] = p.conj() * (1.0 / m2);
        }
        let mut x = b[n - 1] * inv_p[n - 1];
        let mut out = if self.output == n - 1 {
            x
        } else {
            Complex64::new(0.0, 0.0)
        };
        for k in (0..n - 1).rev() {
            x = (b[k] - e[k] * x) * inv_p[k];
            if k == self.output {
                out = x;
            }
        }
        Some(out)
    }
}

impl LinearModel {
    /// [`LinearModel::chain_response`] at four angular frequencies at once, lane by lane the
    /// same operations (so the same values); `None` if any lane meets a tiny pivot.
    fn chain_response4(&self, ch: &Chain, w: [f64; 4]) -> Option<[Complex64; 4]> {
        type L = [f64; 4];
        let z = [0.0f64; 4];
        let n = self.n;
        let w2: L = w.map(|x| x * x);
        let mut scale = z;
        let (mut d_re, mut d_im) = ([z; MAX_DOF], [z; MAX_DOF]);
        let (mut e_re, mut e_im) = ([z; MAX_DOF], [z; MAX_DOF]);
        for i in 0..n {
            for l in 0..4 {
                let re = self.k[i][i] - w2[l] * self.mass[i];
                let im = w[l] * self.c[i][i];
                d_re[i][l] = re;
                d_im[i][l] = im;
                scale[l] = scale[l].max(re.abs() + im.abs());
                if i + 1 < n {
                    let (re, im) = (self.k[i][i + 1], w[l] * self.c[i][i + 1]);
                    e_re[i][l] = re;
                    e_im[i][l] = im;
                    scale[l] = scale[l].max(re.abs() + im.abs());
                }
            }
        }
        let tiny2: L = scale.map(|x| (1e-13 * x) * (1e-13 * x));
        let (mut b_re, mut b_im) = ([z; MAX_DOF], [z; MAX_DOF]);
        let dof = ch.input.dof;
        for l in 0..4 {
            b_re[dof][l] = ch.input.k_n_per_m;
            b_im[dof][l] = w[l] * ch.input.c_ns_per_m;
        }
        let (mut ip_re, mut ip_im) = ([z; MAX_DOF], [z; MAX_DOF]);
        let (mut p_re, mut p_im) = (d_re[0], d_im[0]);
        for k in 0..n {
            for l in 0..4 {
                if k > 0 {
                    // l = e·inv_p; p = d − l·e; b −= l·b (complex, as Complex64 multiplies)
                    let (er, ei) = (e_re[k - 1][l], e_im[k - 1][l]);
                    let (qr, qi) = (ip_re[k - 1][l], ip_im[k - 1][l]);
                    let (lr, li) = (er * qr - ei * qi, er * qi + ei * qr);
                    p_re[l] = d_re[k][l] - (lr * er - li * ei);
                    p_im[l] = d_im[k][l] - (lr * ei + li * er);
                    let (br, bi) = (b_re[k - 1][l], b_im[k - 1][l]);
                    b_re[k][l] -= lr * br - li * bi;
                    b_im[k][l] -= lr * bi + li * br;
                }
                let m2 = p_re[l] * p_re[l] + p_im[l] * p_im[l];
                if m2.partial_cmp(&tiny2[l]) != Some(std::cmp::Ordering::Greater) {
                    return None;
                }
                let s = 1.0 / m2;
                ip_re[k][l] = p_re[l] * s;
                ip_im[k][l] = -p_im[l] * s;
            }
        }
        let mut out = [Complex64::new(0.0, 0.0); 4];
        for (l, o) in out.iter_mut().enumerate() {
            let mul = |ar: f64, ai: f64, br: f64, bi: f64| (ar * br - ai * bi, ar * bi + ai * br);
            let (mut xr, mut xi) = mul(
                b_re[n - 1][l],
                b_im[n - 1][l],
                ip_re[n - 1][l],
                ip_im[n - 1][l],
            );
            if self.output == n - 1 {
                *o = Complex64::new(xr, xi);
            }
            for k in (0..n - 1).rev() {
                let (tr, ti) = mul(e_re[k][l], e_im[k][l], xr, xi);
                (xr, xi) = mul(b_re[k][l] - tr, b_im[k][l] - ti, ip_re[k][l], ip_im[k][l]);
                if k == self.output {
                    *o = Complex64::new(xr, xi);
                }
            }
        }
        Some(out)
    }
}

/// A logarithmic frequency grid with composite-Simpson weights in ln f, and Wk² at its nodes
/// (build once, reuse for every evaluation).
#[derive(Debug, Clone, PartialEq)]
pub struct RideGrid {
    /// Node frequencies \[Hz\], ascending.
    pub f_hz: Vec<f64>,
    /// Quadrature weights \[Hz\] (∫ F df ≈ Σ weight_i·F(f_i)).
    pub weight: Vec<f64>,
    /// Wk(f_i)² [-].
    pub wk2: Vec<f64>,
    /// Step in ln f [-].
    pub step_ln: f64,
}

impl RideGrid {
    /// Grid over [`f_min_hz`, `f_max_hz`] (0 < min < max, finite) with `intervals` (even, >= 2)
    /// equal steps in ln f.
    pub fn new(f_min_hz: f64, f_max_hz: f64, intervals: usize) -> Result<Self> {
        check_positive("ride.f_min_hz", f_min_hz)?;
        check_positive("ride.f_max_hz", f_max_hz)?;
        if f_max_hz <= f_min_hz {
            return Err(Error::invalid(
                "ride.f_max_hz",
                format!("must exceed f_min_hz ({f_min_hz}), got {f_max_hz}"),
            ));
        }
        if intervals < 2 || !intervals.is_multiple_of(2) || intervals > 1_000_000 {
            return Err(Error::invalid(
                "ride.intervals",
                format!("must be even and between 2 and 1e6, got {intervals}"),
            ));
        }
        let h = (f_max_hz / f_min_hz).ln() / intervals as f64;
        let mut f_hz = Vec::with_capacity(intervals + 1);
        let mut weight = Vec::with_capacity(intervals + 1);
        let mut wk2 = Vec::with_capacity(intervals + 1);
        for i in 0..=intervals {
            let f = f_min_hz * (h * i as f64).exp();
            let s = if i == 0 || i == intervals {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            };
            f_hz.push(f);
            // d f = f d(ln f)
            weight.push(s * h / 3.0 * f);
            wk2.push(wk_weight(f).powi(2));
        }
        Ok(Self {
            f_hz,
            weight,
            wk2,
            step_ln: h,
        })
    }

    /// Whether the grid resolves the lightest damped mode: a resonance of damping ratio ζ spans
    /// about 2ζ in ln f; `step_ln <= ζ_min/2` keeps the quadrature error near 0.1 % (measured on
    /// the 4-DOF chain with ζ_min 0.085–0.25).
    pub fn resolves(&self, modes: &Modes) -> bool {
        self.step_ln <= 0.5 * min_damping(modes)
    }

    /// A grid over the same band fine enough for `modes` (see [`RideGrid::resolves`]); at most
    /// [`MAX_REFINED_INTERVALS`] steps, else [`Error::Numerical`].
    pub fn refined_for(&self, modes: &Modes) -> Result<RideGrid> {
        let (lo, hi) = (self.f_hz[0], self.f_hz[self.f_hz.len() - 1]);
        let zmin = min_damping(modes);
        let need = ((hi / lo).ln() / (0.5 * zmin)).ceil() as usize;
        let need = need + need % 2;
        if zmin.is_nan() || zmin <= 0.0 || need > MAX_REFINED_INTERVALS {
            return Err(Error::Numerical(format!(
                "ride grid: a mode with damping ratio {zmin:.2e} needs more than \
                 {MAX_REFINED_INTERVALS} frequency steps"
            )));
        }
        RideGrid::new(lo, hi, need.max(self.f_hz.len() - 1))
    }
}

/// Largest grid [`RideGrid::refined_for`] builds.
pub const MAX_REFINED_INTERVALS: usize = 200_000;

fn min_damping(modes: &Modes) -> f64 {
    modes
        .damping_ratios
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min)
}

/// Solve `a·x = b` for the leading `n×n` block in place (x returned in `b`), Gaussian elimination
/// with partial pivoting. A pivot below `1e-13·scale` (scale = largest |re| + |im| of `a`) is
/// reported as singular.
fn solve_in_place<const N: usize>(
    a: &mut [[Complex64; N]; N],
    b: &mut [Complex64; N],
    scale: f64,
) -> Result<()> {
    let n = N;
    let tiny = 1e-13 * scale;
    for col in 0..n {
        let mut piv = col;
        let mut best = a[col][col].norm_sqr();
        for r in col + 1..n {
            let v = a[r][col].norm_sqr();
            if v > best {
                best = v;
                piv = r;
            }
        }
        if best.is_nan() || best.sqrt() <= tiny {
            return Err(Error::Numerical(
                "ride model: singular dynamic stiffness matrix (undamped resonance at a grid \
                 frequency?)"
                    .into(),
            ));
        }
        if piv != col {
            a.swap(piv, col);
            b.swap(piv, col);
        }
        let inv = a[col][col].inv();
        for r in col + 1..n {
            let f = a[r][col] * inv;
            if f != Complex64::new(0.0, 0.0) {
                for c in col + 1..n {
                    let t = a[col][c];
                    a[r][c] -= f * t;
                }
                let t = b[col];
                b[r] -= f * t;
            }
        }
    }
    for r in (0..n).rev() {
        let mut s = b[r];
        for c in r + 1..n {
            s -= a[r][c] * b[c];
        }
        b[r] = s / a[r][r];
    }
    Ok(())
}

/// Cyclic Jacobi eigenvalue iteration for a symmetric `n×n` block. Returns eigenvalues and the
/// eigenvector matrix (columns).
fn jacobi_eigen(
    mut a: [[f64; MAX_DOF]; MAX_DOF],
    n: usize,
) -> ([f64; MAX_DOF], [[f64; MAX_DOF]; MAX_DOF]) {
    let mut v = [[0.0; MAX_DOF]; MAX_DOF];
    for i in 0..n {
        v[i][i] = 1.0;
    }
    let norm: f64 = (0..n)
        .flat_map(|i| (0..n).map(move |j| (i, j)))
        .map(|(i, j)| a[i][j] * a[i][j])
        .sum::<f64>()
        .sqrt();
    for _sweep in 0..100 {
        let mut off = 0.0;
        for i in 0..n {
            for j in i + 1..n {
                off += a[i][j] * a[i][j];
            }
        }
        if off.sqrt() <= 1e-15 * norm {
            break;
        }
        for p in 0..n {
            for q in p + 1..n {
                if a[p][q].abs() <= 1e-300 {
                    continue;
                }
                let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for k in 0..n {
                    let akp = a[k][p];
                    let akq = a[k][q];
                    a[k][p] = c * akp - s * akq;
                    a[k][q] = s * akp + c * akq;
                }
                for k in 0..n {
                    let apk = a[p][k];
                    let aqk = a[q][k];
                    a[p][k] = c * apk - s * aqk;
                    a[q][k] = s * apk + c * aqk;
                }
                for k in 0..n {
                    let vkp = v[k][p];
                    let vkq = v[k][q];
                    v[k][p] = c * vkp - s * vkq;
                    v[k][q] = s * vkp + c * vkq;
                }
            }
        }
    }
    let mut lambda = [0.0; MAX_DOF];
    for i in 0..n {
        lambda[i] = a[i][i];
    }
    (lambda, v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chain_solve_matches_the_dense_solve() {
        use crate::constraints::ride::{RideModel, RideSettings, tests::quarter};
        let g = RideSettings::default().grid().unwrap();
        let road = RoadRoughness::from_phi0(crate::mission::road::RoadClass::Bad.phi0_m3());
        for (frame, tyre_k) in [(3_600.0, 1.4e6), (500.0, 4.0e5), (9_000.0, 3.0e6)] {
            let m: RideModel = quarter(frame, tyre_k);
            let lin = m.linear_model().unwrap();
            assert!(lin.chain().is_some());
            for v in [1.0, 12.0, 27.0] {
                for weighted in [true, false] {
                    let a = lin.mean_square(&g, &road, v, weighted).unwrap();
                    // the same integral by the pivoted dense solve at every frequency
                    let b: f64 = (0..g.f_hz.len())
                        .map(|i| {
                            let f = g.f_hz[i];
                            let h = lin.acceleration_transfer(2.0 * PI * f, v).unwrap();
                            let w2 = if weighted { g.wk2[i] } else { 1.0 };
                            g.weight[i] * h.norm_sqr() * w2 * road.temporal_psd_m2_per_hz(f, v)
                        })
                        .sum();
                    assert!((a / b - 1.0).abs() < 1e-13, "{a} {b}");
                }
            }
            for &f in &g.f_hz {
                let w = 2.0 * PI * f;
                let h = lin.chain_response(&lin.chain().unwrap(), w).unwrap() * (-(w * w));
                let d = lin.acceleration_transfer(w, 1.0).unwrap();
                assert!((h - d).norm() <= 1e-13 * d.norm(), "{f} {h} {d}");
            }
        }
    }
    #[test]
    fn four_at_once_equals_one_at_a_time_bit_for_bit() {
        use crate::constraints::ride::{RideModel, RideSettings, tests::quarter};
        let g = RideSettings::default().grid().unwrap();
        for (frame, tyre_k) in [(3_600.0, 1.4e6), (500.0, 4.0e5), (9_000.0, 3.0e6)] {
            let m: RideModel = quarter(frame, tyre_k);
            let lin = m.linear_model().unwrap();
            let ch = lin.chain().unwrap();
            for fs in g.f_hz.chunks_exact(4) {
                let ws = [0, 1, 2, 3].map(|k| 2.0 * PI * fs[k]);
                let four = lin.chain_response4(&ch, ws).unwrap();
                for k in 0..4 {
                    assert_eq!(
                        four[k],
                        lin.chain_response(&ch, ws[k]).unwrap(),
                        "{}",
                        fs[k]
                    );
                }
            }
            // the two-DOF quarter car too, and its output at the other end of the chain
            let mut q = quarter_car(400.0, 50.0, 2e4, 1.5e3, 2e5);
            let chq = q.chain().unwrap();
            for out in [0, 1] {
                q.output = out;
                let ws = [3.0, 20.0, 60.0, 400.0];
                let four = q.chain_response4(&chq, ws).unwrap();
                for k in 0..4 {
                    assert_eq!(four[k], q.chain_response(&chq, ws[k]).unwrap());
                }
            }
        }
    }
    use approx::assert_relative_eq;

    fn quarter_car(ms: f64, mu: f64, ks: f64, c: f64, kt: f64) -> LinearModel {
        let mut m = LinearModel::new(&[ms, mu], &["ms", "mu"]).unwrap();
        m.connect(0, 1, ks, c, "ks", "c").unwrap();
        m.road_input(1, kt, 0.0, 0.0, "kt", "ct").unwrap();
        m
    }

    #[test]
    fn single_dof_transfer_closed_form() {
        // m z̈ + c ż + k z = k z_r + c ż_r ⇒ H = −ω²(k + iωc)/(k − ω²m + iωc).
        let (m, k, c) = (500.0, 2e5, 3e3);
        let mut model = LinearModel::new(&[m], &["m"]).unwrap();
        model.road_input(0, k, c, 0.0, "k", "c").unwrap();
        for w in [1.0, 20.0, 77.0] {
            let h = model.acceleration_transfer(w, 10.0).unwrap();
            let want = Complex64::new(k, w * c) / Complex64::new(k - w * w * m, w * c) * (-w * w);
            assert_relative_eq!(h.re, want.re, max_relative = 1e-12);
            assert_relative_eq!(h.im, want.im, max_relative = 1e-12);
        }
    }

    #[test]
    fn natural_frequencies_of_quarter_car_closed_form() {
        // Undamped 2-DOF: ω² roots of ms mu λ² − (ks mu + (ks + kt) ms) λ + ks kt = 0.
        let (ms, mu, ks, kt) = (3000.0, 700.0, 4e5, 2.8e6);
        let model = quarter_car(ms, mu, ks, 2e4, kt);
        let modes = model.modes().unwrap();
        let b = ks * mu + (ks + kt) * ms;
        let disc = (b * b - 4.0 * ms * mu * ks * kt).sqrt();
        let l1 = (b - disc) / (2.0 * ms * mu);
        let l2 = (b + disc) / (2.0 * ms * mu);
        assert_relative_eq!(
            modes.natural_frequencies_hz[0],
            l1.sqrt() / (2.0 * PI),
            max_relative = 1e-12
        );
        assert_relative_eq!(
            modes.natural_frequencies_hz[1],
            l2.sqrt() / (2.0 * PI),
            max_relative = 1e-12
        );
    }

    #[test]
    fn undamped_model_and_floating_mass_are_reported() {
        let model = quarter_car(3000.0, 700.0, 4e5, 0.0, 2.8e6);
        assert!(matches!(model.checked_modes(), Err(Error::Numerical(_))));
        // A mass with no spring path to the road: K singular.
        let mut m = LinearModel::new(&[100.0, 200.0], &["a", "b"]).unwrap();
        m.road_input(1, 1e5, 100.0, 0.0, "k", "c").unwrap();
        assert!(matches!(m.modes(), Err(Error::Numerical(_))));
        // Zero/negative stiffness or mass → Invalid naming the field.
        let mut m = LinearModel::new(&[100.0], &["a"]).unwrap();
        assert!(matches!(m.road_input(0, 0.0, 1.0, 0.0, "tyre.k", "tyre.c"),
            Err(Error::Invalid { field, .. }) if field == "tyre.k"));
        assert!(matches!(LinearModel::new(&[-1.0], &["seat.mass_kg"]),
            Err(Error::Invalid { field, .. }) if field == "seat.mass_kg"));
    }

    #[test]
    fn grid_integrates_a_known_function() {
        // ∫ f^-2 df over [0.5, 80] = 1/0.5 − 1/80.
        let g = RideGrid::new(0.5, 80.0, 64).unwrap();
        let s: f64 = g.f_hz.iter().zip(&g.weight).map(|(f, w)| w / (f * f)).sum();
        assert_relative_eq!(s, 2.0 - 1.0 / 80.0, max_relative = 1e-5);
        assert!(RideGrid::new(0.5, 80.0, 7).is_err());
        assert!(RideGrid::new(80.0, 0.5, 8).is_err());
    }
}
