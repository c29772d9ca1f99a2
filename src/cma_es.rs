//! CMA-ES, the covariance matrix adaptation evolution strategy, as Hansen's tutorial
//! describes it ("The CMA Evolution Strategy: A Tutorial", 2016): the (μ/μ_w, λ)-CMA-ES
//! with weighted recombination, cumulative step-size adaptation, the rank-one and rank-μ
//! updates of C, and the tutorial's default parameters. It is the core that a CMA-ME
//! emitter drives, in ask/tell form: [`CmaEs::ask`] draws λ candidates, [`CmaEs::tell`]
//! takes their ranking, best first, by whatever rule the caller has (CMA-ME ranks new cells
//! first, then improvements), and optionally how many of them are parents.
//!
//! Not here: fitness, archives, bounds or the choice of when to restart (an emitter's
//! rule); [`CmaEs::should_restart`] only says when the distribution itself has degenerated.
//! Only the positive weights are used (no active CMA): the tutorial's w_i = 0 for i > μ.
//!
//! Deterministic: one `Pcg64` seeded with the seed draws every sample, in candidate order
//! then coordinate order, and the whole state, the generator included, serialises, so a
//! state stored mid-run and read back continues with identical candidates.

use nalgebra::{DMatrix, DVector, SymmetricEigen};
use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};
use rand_pcg::Pcg64;
use serde::{Deserialize, Serialize};

/// A parameter CMA-ES refuses, or a `tell` that does not fit the last `ask`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CmaError {
    #[error("CMA-ES: the initial mean is empty (it needs at least one dimension)")]
    EmptyMean,
    #[error("CMA-ES: the initial mean's coordinate {index} is {value}, not a finite number")]
    NonFiniteMean { index: usize, value: f64 },
    #[error("CMA-ES: σ0 = {0} must be a finite number > 0")]
    BadSigma(f64),
    #[error("CMA-ES: λ = {0} must be at least 2")]
    BadLambda(usize),
    #[error("CMA-ES: tell without a pending ask")]
    NothingAsked,
    #[error("CMA-ES: the ranking has {got} entries for the {lambda} candidates asked")]
    RankingLength { got: usize, lambda: usize },
    #[error("CMA-ES: the ranking is not a permutation of 0..{lambda} (entry {entry})")]
    NotAPermutation { entry: usize, lambda: usize },
    #[error("CMA-ES: {parents} parents is not in 1..={lambda}")]
    BadParents { parents: usize, lambda: usize },
}

/// The learning rates and damping that follow from n and the recombination weights, each
/// the tutorial's default (its Table 1 and eqs. 49–58, with positive weights only).
#[derive(Debug, Clone, PartialEq)]
struct Strategy {
    /// w_1 ≥ … ≥ w_k > 0, summing to 1.
    weights: Vec<f64>,
    /// μ_eff = 1 / Σ w_i².
    mu_eff: f64,
    c_sigma: f64,
    d_sigma: f64,
    c_c: f64,
    c_1: f64,
    c_mu: f64,
}

impl Strategy {
    /// For k parents with the unnormalised weights w'_i = ln(top) − ln i, i = 1..k.
    fn new(n: usize, k: usize, top: f64) -> Strategy {
        let raw: Vec<f64> = (1..=k).map(|i| top.ln() - (i as f64).ln()).collect();
        let sum: f64 = raw.iter().sum();
        let weights: Vec<f64> = raw.iter().map(|w| w / sum).collect();
        let mu_eff = 1.0 / weights.iter().map(|w| w * w).sum::<f64>();
        let n = n as f64;
        let c_sigma = (mu_eff + 2.0) / (n + mu_eff + 5.0);
        let d_sigma = 1.0 + 2.0 * (((mu_eff - 1.0) / (n + 1.0)).sqrt() - 1.0).max(0.0) + c_sigma;
        let c_c = (4.0 + mu_eff / n) / (n + 4.0 + 2.0 * mu_eff / n);
        // α_cov = 2 in both rates.
        let c_1 = 2.0 / ((n + 1.3).powi(2) + mu_eff);
        let c_mu =
            (1.0 - c_1).min(2.0 * (mu_eff - 2.0 + 1.0 / mu_eff) / ((n + 2.0).powi(2) + mu_eff));
        Strategy {
            weights,
            mu_eff,
            c_sigma,
            d_sigma,
            c_c,
            c_1,
            c_mu,
        }
    }

    /// The tutorial's default for λ candidates: μ = ⌊λ/2⌋ parents, w'_i = ln((λ+1)/2) − ln i.
    fn default_for(n: usize, lambda: usize) -> Strategy {
        Strategy::new(n, lambda / 2, (lambda as f64 + 1.0) / 2.0)
    }

    /// k parents chosen by the caller (CMA-ME's "filter" rule: the successful candidates):
    /// the weights of a population of 2k, w'_i = ln(k + ½) − ln i, all positive for i ≤ k.
    /// For k = μ and an even λ these are the default weights.
    fn for_parents(n: usize, k: usize) -> Strategy {
        Strategy::new(n, k, k as f64 + 0.5)
    }
}

/// One CMA-ES search distribution N(m, σ² C) and its evolution paths. See the module doc.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct CmaEs {
    lambda: usize,
    mean: DVector<f64>,
    sigma: f64,
    cov: DMatrix<f64>,
    /// C = B D² Bᵀ: B's columns the eigenvectors, `d` the square roots of the eigenvalues.
    b: DMatrix<f64>,
    d: DVector<f64>,
    p_sigma: DVector<f64>,
    p_c: DVector<f64>,
    /// Generations told since the last (re)start.
    generation: u64,
    /// The eigendecomposition of C failed or gave an eigenvalue ≤ 0 or not finite.
    degenerate: bool,
    /// y_k = B D z_k of the candidates of the last `ask` (x_k = m + σ y_k), until `tell`.
    pending: Option<Vec<DVector<f64>>>,
    rng: Pcg64,
}

/// λ = 4 + ⌊3 ln n⌋, the tutorial's default population size for n dimensions.
pub fn default_lambda(n: usize) -> usize {
    4 + (3.0 * (n as f64).ln()).floor() as usize
}

/// E‖N(0, I)‖ ≈ √n (1 − 1/(4n) + 1/(21n²)).
fn expected_norm(n: usize) -> f64 {
    let n = n as f64;
    n.sqrt() * (1.0 - 1.0 / (4.0 * n) + 1.0 / (21.0 * n * n))
}

fn check_start(mean: &DVector<f64>, sigma0: f64) -> Result<(), CmaError> {
    if mean.is_empty() {
        return Err(CmaError::EmptyMean);
    }
    if let Some((index, &value)) = mean.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(CmaError::NonFiniteMean { index, value });
    }
    if !(sigma0.is_finite() && sigma0 > 0.0) {
        return Err(CmaError::BadSigma(sigma0));
    }
    Ok(())
}

impl CmaEs {
    /// A search around `mean` with step size `sigma0`, C = I, λ candidates per generation
    /// ([`default_lambda`] when None), every draw from `Pcg64::seed_from_u64(seed)`.
    pub fn new(
        mean: DVector<f64>,
        sigma0: f64,
        lambda: Option<usize>,
        seed: u64,
    ) -> Result<CmaEs, CmaError> {
        check_start(&mean, sigma0)?;
        let n = mean.len();
        let lambda = lambda.unwrap_or_else(|| default_lambda(n));
        if lambda < 2 {
            return Err(CmaError::BadLambda(lambda));
        }
        Ok(CmaEs {
            lambda,
            sigma: sigma0,
            cov: DMatrix::identity(n, n),
            b: DMatrix::identity(n, n),
            d: DVector::from_element(n, 1.0),
            p_sigma: DVector::zeros(n),
            p_c: DVector::zeros(n),
            generation: 0,
            degenerate: false,
            pending: None,
            rng: Pcg64::seed_from_u64(seed),
            mean,
        })
    }

    /// Starts again from `mean` with step size `sigma0`: C = I, paths zero, generation 0,
    /// any pending ask dropped. λ stays, and the generator goes on where it was, so a
    /// restart draws new samples.
    pub fn reset(&mut self, mean: DVector<f64>, sigma0: f64) -> Result<(), CmaError> {
        check_start(&mean, sigma0)?;
        let n = mean.len();
        self.mean = mean;
        self.sigma = sigma0;
        self.cov = DMatrix::identity(n, n);
        self.b = DMatrix::identity(n, n);
        self.d = DVector::from_element(n, 1.0);
        self.p_sigma = DVector::zeros(n);
        self.p_c = DVector::zeros(n);
        self.generation = 0;
        self.degenerate = false;
        self.pending = None;
        Ok(())
    }

    /// λ candidates x_k = m + σ B D z_k, z_k ~ N(0, I). A second ask before a tell draws a
    /// new batch and forgets the first.
    pub fn ask(&mut self) -> Vec<DVector<f64>> {
        let n = self.dimension();
        let bd = &self.b * DMatrix::from_diagonal(&self.d);
        let ys: Vec<DVector<f64>> = (0..self.lambda)
            .map(|_| {
                let z = DVector::from_fn(n, |_, _| StandardNormal.sample(&mut self.rng));
                &bd * z
            })
            .collect();
        let xs = ys.iter().map(|y| &self.mean + self.sigma * y).collect();
        self.pending = Some(ys);
        xs
    }

    /// Updates the distribution from the last ask's candidates, `ranking` their indices
    /// best first (a permutation of 0..λ), with the default μ = ⌊λ/2⌋ parents.
    pub fn tell(&mut self, ranking: &[usize]) -> Result<(), CmaError> {
        let strategy = Strategy::default_for(self.dimension(), self.lambda);
        self.update(ranking, &strategy)
    }

    /// As [`CmaEs::tell`], with the first `parents` of the ranking recombined (1..=λ; for
    /// CMA-ME's "filter" rule, the number of candidates the archive took), weighted as
    /// [`Strategy::for_parents`] says.
    pub fn tell_parents(&mut self, ranking: &[usize], parents: usize) -> Result<(), CmaError> {
        if parents == 0 || parents > self.lambda {
            return Err(CmaError::BadParents {
                parents,
                lambda: self.lambda,
            });
        }
        let strategy = Strategy::for_parents(self.dimension(), parents);
        self.update(ranking, &strategy)
    }

    fn check_ranking(&self, ranking: &[usize]) -> Result<(), CmaError> {
        let lambda = self.lambda;
        if self.pending.is_none() {
            return Err(CmaError::NothingAsked);
        }
        if ranking.len() != lambda {
            return Err(CmaError::RankingLength {
                got: ranking.len(),
                lambda,
            });
        }
        let mut seen = vec![false; lambda];
        for &entry in ranking {
            if entry >= lambda || std::mem::replace(&mut seen[entry], true) {
                return Err(CmaError::NotAPermutation { entry, lambda });
            }
        }
        Ok(())
    }

    /// The tutorial's generation step (its eqs. 41–47), y_i the i-th best candidate's step.
    fn update(&mut self, ranking: &[usize], s: &Strategy) -> Result<(), CmaError> {
        self.check_ranking(ranking)?;
        let ys = self.pending.take().expect("checked above");
        let n = self.dimension();
        let parents: Vec<&DVector<f64>> =
            ranking[..s.weights.len()].iter().map(|&k| &ys[k]).collect();
        let mut y_w = DVector::zeros(n);
        for (w, y) in s.weights.iter().zip(&parents) {
            y_w.axpy(*w, y, 1.0);
        }
        self.mean.axpy(self.sigma, &y_w, 1.0);

        // C^{-1/2} y_w = B D⁻¹ Bᵀ y_w.
        let mut whitened = self.b.tr_mul(&y_w);
        whitened.component_div_assign(&self.d);
        let whitened = &self.b * whitened;
        let c_sigma = s.c_sigma;
        self.p_sigma *= 1.0 - c_sigma;
        self.p_sigma.axpy(
            (c_sigma * (2.0 - c_sigma) * s.mu_eff).sqrt(),
            &whitened,
            1.0,
        );

        self.generation += 1;
        let norm = self.p_sigma.norm();
        let h_sigma = self.stalled_below(norm, c_sigma);
        self.p_c *= 1.0 - s.c_c;
        if h_sigma {
            self.p_c
                .axpy((s.c_c * (2.0 - s.c_c) * s.mu_eff).sqrt(), &y_w, 1.0);
        }
        self.update_covariance(s, h_sigma, &parents);
        self.sigma *= ((c_sigma / s.d_sigma) * (norm / expected_norm(n) - 1.0)).exp();
        self.decompose();
        Ok(())
    }

    /// h_σ: ‖p_σ‖ / √(1 − (1 − c_σ)^{2(g+1)}) < (1.4 + 2/(n+1)) E‖N(0, I)‖, which stalls
    /// p_c's update while p_σ is long (σ is growing fast).
    fn stalled_below(&self, norm: f64, c_sigma: f64) -> bool {
        let n = self.dimension();
        let g = self.generation as f64;
        let corrected = norm / (1.0 - (1.0 - c_sigma).powf(2.0 * g)).sqrt();
        corrected < (1.4 + 2.0 / (n as f64 + 1.0)) * expected_norm(n)
    }

    /// C ← (1 + c_1 δ(h_σ) − c_1 − c_μ) C + c_1 p_c p_cᵀ + c_μ Σ w_i y_i y_iᵀ (eq. 47;
    /// Σ w_i = 1), δ(h_σ) = (1 − h_σ) c_c (2 − c_c).
    fn update_covariance(&mut self, s: &Strategy, h_sigma: bool, parents: &[&DVector<f64>]) {
        let delta = if h_sigma { 0.0 } else { s.c_c * (2.0 - s.c_c) };
        self.cov *= 1.0 + s.c_1 * delta - s.c_1 - s.c_mu;
        self.cov.ger(s.c_1, &self.p_c, &self.p_c, 1.0);
        for (w, y) in s.weights.iter().zip(parents) {
            self.cov.ger(s.c_mu * w, y, y, 1.0);
        }
    }

    /// B and D from C, C symmetrised first. A failed decomposition, or an eigenvalue that
    /// is not finite and > 0, marks the state degenerate and keeps the last B and D.
    fn decompose(&mut self) {
        self.cov = (&self.cov + self.cov.transpose()) * 0.5;
        if !self.cov.iter().all(|c| c.is_finite()) {
            self.degenerate = true;
            return;
        }
        match SymmetricEigen::try_new(self.cov.clone(), f64::EPSILON, 0) {
            Some(eigen) if eigen.eigenvalues.iter().all(|&e| e.is_finite() && e > 0.0) => {
                self.d = eigen.eigenvalues.map(f64::sqrt);
                self.b = eigen.eigenvectors;
            }
            _ => self.degenerate = true,
        }
    }

    /// The largest over the smallest eigenvalue of C.
    pub fn condition_number(&self) -> f64 {
        let (lo, hi) = (self.d.min(), self.d.max());
        (hi * hi) / (lo * lo)
    }

    /// Whether the distribution has degenerated and a restart is due: C could not be
    /// decomposed or has an eigenvalue ≤ 0, its condition number is over 1e14, or the
    /// longest axis of σ² C is under 1e-11 (pyribs' `check_stop` thresholds), or σ or the
    /// mean is no longer finite. Not the emitter's rules (no improvement, flat fitness).
    pub fn should_restart(&self) -> bool {
        self.degenerate
            || !self.sigma.is_finite()
            || !self.mean.iter().all(|m| m.is_finite())
            || self.condition_number() > 1e14
            || self.sigma * self.d.max() < 1e-11
    }

    pub fn dimension(&self) -> usize {
        self.mean.len()
    }

    pub fn lambda(&self) -> usize {
        self.lambda
    }

    /// The default number of parents, μ = ⌊λ/2⌋.
    pub fn mu(&self) -> usize {
        self.lambda / 2
    }

    pub fn mean(&self) -> &DVector<f64> {
        &self.mean
    }

    pub fn sigma(&self) -> f64 {
        self.sigma
    }

    pub fn covariance(&self) -> &DMatrix<f64> {
        &self.cov
    }

    /// Generations told since the last (re)start.
    pub fn generation(&self) -> u64 {
        self.generation
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sphere(x: &DVector<f64>) -> f64 {
        x.norm_squared()
    }

    fn rosenbrock(x: &DVector<f64>) -> f64 {
        (0..x.len() - 1)
            .map(|i| 100.0 * (x[i + 1] - x[i] * x[i]).powi(2) + (1.0 - x[i]).powi(2))
            .sum()
    }

    /// The candidates' indices by ascending f.
    fn ranking(f: &[f64]) -> Vec<usize> {
        let mut order: Vec<usize> = (0..f.len()).collect();
        order.sort_by(|&a, &b| f[a].total_cmp(&f[b]));
        order
    }

    /// Evaluations until a candidate has f < target (whole generations), or None after
    /// `budget` evaluations.
    fn evaluations_to(
        es: &mut CmaEs,
        f: fn(&DVector<f64>) -> f64,
        target: f64,
        budget: usize,
    ) -> Option<usize> {
        let mut evaluations = 0;
        while evaluations < budget {
            let values: Vec<f64> = es.ask().iter().map(f).collect();
            evaluations += values.len();
            if values.iter().any(|&v| v < target) {
                return Some(evaluations);
            }
            es.tell(&ranking(&values)).unwrap();
        }
        None
    }

    #[test]
    fn the_tutorials_defaults_in_10_d() {
        assert_eq!(default_lambda(10), 10);
        let s = Strategy::default_for(10, 10);
        assert_eq!(s.weights.len(), 5);
        assert!((s.weights.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        assert!(s.weights.windows(2).all(|w| w[0] > w[1]));
        // μ_eff ≈ 3.17 for λ = 10 (the tutorial: μ_eff ≈ λ/4).
        assert!((s.mu_eff - 3.1672).abs() < 1e-3, "{}", s.mu_eff);
        let es = CmaEs::new(DVector::zeros(10), 1.0, None, 0).unwrap();
        assert_eq!((es.lambda(), es.mu()), (10, 5));
    }

    #[test]
    fn sphere_10_d_converges() {
        for seed in 0..3 {
            let mut es = CmaEs::new(DVector::from_element(10, 3.0), 2.0, None, seed).unwrap();
            let n = evaluations_to(&mut es, sphere, 1e-8, 20_000);
            // Hansen's tutorial and the cmaes package both need about 1 500 here.
            assert!(n.is_some_and(|n| n < 3_000), "seed {seed}: {n:?}");
        }
    }

    #[test]
    fn rosenbrock_10_d_converges() {
        for seed in 0..3 {
            let mut es = CmaEs::new(DVector::zeros(10), 0.5, None, seed).unwrap();
            let n = evaluations_to(&mut es, rosenbrock, 1e-8, 50_000);
            assert!(n.is_some_and(|n| n < 15_000), "seed {seed}: {n:?}");
        }
    }

    #[test]
    fn a_random_ranking_does_not_converge() {
        // The test above can fail: told a ranking that ignores f, CMA-ES does not find 1e-8.
        let mut es = CmaEs::new(DVector::from_element(10, 3.0), 2.0, None, 0).unwrap();
        let mut reversed = |x: &DVector<f64>| -sphere(x);
        let mut evaluations = 0;
        while evaluations < 5_000 {
            let values: Vec<f64> = es.ask().iter().map(&mut reversed).collect();
            evaluations += values.len();
            assert!(values.iter().all(|&v| -v > 1e-8));
            es.tell(&ranking(&values)).unwrap();
        }
    }

    fn generations(es: &mut CmaEs, count: usize) -> Vec<Vec<DVector<f64>>> {
        (0..count)
            .map(|_| {
                let xs = es.ask();
                let values: Vec<f64> = xs.iter().map(rosenbrock).collect();
                es.tell(&ranking(&values)).unwrap();
                xs
            })
            .collect()
    }

    #[test]
    fn a_seed_fixes_the_draws() {
        let start = DVector::from_element(5, 0.5);
        let mut a = CmaEs::new(start.clone(), 0.3, None, 11).unwrap();
        let mut b = CmaEs::new(start.clone(), 0.3, None, 11).unwrap();
        let mut c = CmaEs::new(start, 0.3, None, 12).unwrap();
        let (xa, xb, xc) = (
            generations(&mut a, 20),
            generations(&mut b, 20),
            generations(&mut c, 1),
        );
        assert_eq!(xa, xb);
        assert_eq!(a.covariance(), b.covariance());
        assert_ne!(xa[0], xc[0]);
    }

    #[test]
    fn a_state_read_back_continues_identically() {
        let mut es = CmaEs::new(DVector::from_element(6, 1.0), 0.5, Some(8), 3).unwrap();
        generations(&mut es, 15);
        // Between generations, and between an ask and its tell.
        let stored = serde_json::to_string(&es).unwrap();
        let mut resumed: CmaEs = serde_json::from_str(&stored).unwrap();
        assert_eq!(generations(&mut es, 10), generations(&mut resumed, 10));
        let asked = es.ask();
        let mut resumed: CmaEs =
            serde_json::from_str(&serde_json::to_string(&es).unwrap()).unwrap();
        let order = ranking(&asked.iter().map(rosenbrock).collect::<Vec<_>>());
        es.tell(&order).unwrap();
        resumed.tell(&order).unwrap();
        assert_eq!(es.mean(), resumed.mean());
        assert_eq!(es.sigma(), resumed.sigma());
        assert_eq!(generations(&mut es, 10), generations(&mut resumed, 10));
    }

    #[test]
    fn bad_parameters_are_refused_in_one_line() {
        let errors = [
            CmaEs::new(DVector::zeros(0), 1.0, None, 0).unwrap_err(),
            CmaEs::new(DVector::from_vec(vec![0.0, f64::NAN]), 1.0, None, 0).unwrap_err(),
            CmaEs::new(DVector::from_vec(vec![f64::INFINITY]), 1.0, None, 0).unwrap_err(),
            CmaEs::new(DVector::zeros(3), 0.0, None, 0).unwrap_err(),
            CmaEs::new(DVector::zeros(3), -1.0, None, 0).unwrap_err(),
            CmaEs::new(DVector::zeros(3), f64::INFINITY, None, 0).unwrap_err(),
            CmaEs::new(DVector::zeros(3), f64::NAN, None, 0).unwrap_err(),
            CmaEs::new(DVector::zeros(3), 1.0, Some(1), 0).unwrap_err(),
            CmaEs::new(DVector::zeros(3), 1.0, Some(0), 0).unwrap_err(),
        ];
        assert!(matches!(errors[1], CmaError::NonFiniteMean { index: 1, value } if value.is_nan()));
        for e in &errors {
            let line = e.to_string();
            assert!(
                line.starts_with("CMA-ES: ") && !line.contains('\n'),
                "{line}"
            );
        }
        assert_eq!(errors[7].to_string(), "CMA-ES: λ = 1 must be at least 2");
        assert!(CmaEs::new(DVector::zeros(3), 1.0, Some(2), 0).is_ok());
        let mut es = CmaEs::new(DVector::zeros(3), 1.0, None, 0).unwrap();
        assert_eq!(
            es.reset(DVector::zeros(3), 0.0),
            Err(CmaError::BadSigma(0.0))
        );
    }

    #[test]
    fn a_tell_must_fit_the_ask() {
        let mut es = CmaEs::new(DVector::zeros(3), 1.0, Some(4), 0).unwrap();
        assert_eq!(es.tell(&[0, 1, 2, 3]), Err(CmaError::NothingAsked));
        es.ask();
        assert_eq!(
            es.tell(&[0, 1, 2]),
            Err(CmaError::RankingLength { got: 3, lambda: 4 })
        );
        assert_eq!(
            es.tell(&[0, 1, 1, 3]),
            Err(CmaError::NotAPermutation {
                entry: 1,
                lambda: 4
            })
        );
        assert_eq!(
            es.tell(&[0, 1, 2, 4]),
            Err(CmaError::NotAPermutation {
                entry: 4,
                lambda: 4
            })
        );
        assert_eq!(
            es.tell_parents(&[0, 1, 2, 3], 0),
            Err(CmaError::BadParents {
                parents: 0,
                lambda: 4
            })
        );
        assert_eq!(
            es.tell_parents(&[0, 1, 2, 3], 5),
            Err(CmaError::BadParents {
                parents: 5,
                lambda: 4
            })
        );
        // The refusals left the ask pending; a good tell consumes it.
        assert_eq!(es.tell(&[3, 2, 1, 0]), Ok(()));
        assert_eq!(es.tell(&[3, 2, 1, 0]), Err(CmaError::NothingAsked));
    }

    #[test]
    fn mu_parents_are_the_default_tell_for_an_even_lambda() {
        let mut a = CmaEs::new(DVector::from_element(4, 1.0), 0.5, Some(8), 5).unwrap();
        let mut b = a.clone();
        for _ in 0..5 {
            let xs = a.ask();
            assert_eq!(xs, b.ask());
            let order = ranking(&xs.iter().map(sphere).collect::<Vec<_>>());
            a.tell(&order).unwrap();
            b.tell_parents(&order, 4).unwrap();
            assert!((a.mean() - b.mean()).amax() < 1e-12);
            assert!((a.covariance() - b.covariance()).amax() < 1e-12);
        }
    }

    #[test]
    fn any_number_of_parents_keeps_c_positive_definite() {
        for parents in [1, 3, 8] {
            let mut es = CmaEs::new(DVector::from_element(4, 1.0), 0.5, Some(8), 5).unwrap();
            for _ in 0..50 {
                let xs = es.ask();
                let order = ranking(&xs.iter().map(rosenbrock).collect::<Vec<_>>());
                es.tell_parents(&order, parents).unwrap();
            }
            assert!(!es.should_restart(), "{parents} parents");
            assert!(es.sigma().is_finite() && es.sigma() > 0.0);
        }
    }

    #[test]
    fn a_converged_search_asks_for_a_restart_and_reset_starts_afresh() {
        let mut es = CmaEs::new(DVector::from_element(3, 1.0), 1.0, None, 2).unwrap();
        assert!(!es.should_restart());
        let mut told = 0;
        while !es.should_restart() {
            let xs = es.ask();
            es.tell(&ranking(&xs.iter().map(sphere).collect::<Vec<_>>()))
                .unwrap();
            told += 1;
            assert!(told < 5_000, "σ = {} never got small", es.sigma());
        }
        // By the tiny axis (C shrinks with σ on the sphere), not by C's shape.
        assert!(es.sigma() * es.d.max() < 1e-11 && es.condition_number() < 1e3);
        es.reset(DVector::from_element(3, 1.0), 1.0).unwrap();
        assert!(!es.should_restart());
        assert_eq!((es.generation(), es.sigma()), (0, 1.0));
        assert_eq!(es.covariance(), &DMatrix::identity(3, 3));
    }
}
