//! Anderson mixing (type II) of a fixed-point iteration `x <- T(x)`: the next
//! input is the combination of the last `m` outputs whose linearised residual
//! `T(x) - x` is least in the 2-norm. On a linear map it is GMRES in
//! disguise; the friction splitting uses it on `q <- S(g - s mu F q)`, whose
//! plain iteration contracts only by `~ mu kappa1` per step (and not at all
//! where the coating makes `S` steep). Only the inputs are mixed: every
//! accepted iterate is an output of `T`, and the caller judges it by its own
//! residual.

use std::collections::VecDeque;

/// Mixing history: the last `depth` differences of residuals `f = y - x` and
/// of outputs `y`.
#[derive(Debug, Clone)]
pub struct Anderson {
    depth: usize,
    last: Option<(Vec<f64>, Vec<f64>)>,
    df: VecDeque<Vec<f64>>,
    dy: VecDeque<Vec<f64>>,
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(a, b)| a * b).sum()
}

impl Anderson {
    /// A history of at most `depth` steps (`depth = 0`: the plain iteration).
    ///
    /// ```
    /// use wedgecontact_solver::method::anderson::Anderson;
    /// // x = T(x) = 0.5 x + 1 has the fixed point 2; one mixed step finds it
    /// // (to the relative ridge 1e-12 of the least-squares solve)
    /// let mut a = Anderson::new(3);
    /// let t = |x: f64| 0.5 * x + 1.0;
    /// let x1 = a.next(&[0.0], &[t(0.0)]);
    /// let x2 = a.next(&x1, &[t(x1[0])]);
    /// assert!((x2[0] - 2.0).abs() < 1e-10);
    /// ```
    pub fn new(depth: usize) -> Anderson {
        Anderson {
            depth,
            last: None,
            df: VecDeque::new(),
            dy: VecDeque::new(),
        }
    }

    /// Forget the history (after a step that did not help): the next step is
    /// the plain one.
    ///
    /// ```
    /// use wedgecontact_solver::method::anderson::Anderson;
    /// let mut a = Anderson::new(3);
    /// a.next(&[0.0], &[1.0]);
    /// a.restart();
    /// assert_eq!(a.next(&[1.0], &[1.5]), vec![1.5]);
    /// ```
    pub fn restart(&mut self) {
        self.last = None;
        self.df.clear();
        self.dy.clear();
    }

    /// The next input after `y = T(x)`: `y` minus the combination of past
    /// output differences that best cancels the residual `y - x`.
    ///
    /// ```
    /// use wedgecontact_solver::method::anderson::Anderson;
    /// let mut a = Anderson::new(2);
    /// assert_eq!(a.next(&[0.0, 0.0], &[1.0, 2.0]), vec![1.0, 2.0]); // no history yet
    /// ```
    pub fn next(&mut self, x: &[f64], y: &[f64]) -> Vec<f64> {
        let f: Vec<f64> = y.iter().zip(x).map(|(y, x)| y - x).collect();
        if let Some((f0, y0)) = self.last.take() {
            self.df
                .push_back(f.iter().zip(&f0).map(|(a, b)| a - b).collect());
            self.dy
                .push_back(y.iter().zip(&y0).map(|(a, b)| a - b).collect());
            if self.df.len() > self.depth {
                self.df.pop_front();
                self.dy.pop_front();
            }
        }
        self.last = Some((f.clone(), y.to_vec()));
        let gamma = self.coefficients(&f);
        let mut next = y.to_vec();
        for (g, dy) in gamma.iter().zip(&self.dy) {
            for (n, d) in next.iter_mut().zip(dy) {
                *n -= g * d;
            }
        }
        next
    }

    /// `argmin |f - sum gamma_i df_i|` by the normal equations with a relative
    /// ridge (the differences grow nearly parallel as the iteration settles).
    fn coefficients(&self, f: &[f64]) -> Vec<f64> {
        let k = self.df.len();
        if k == 0 {
            return Vec::new();
        }
        let mut a = vec![0.0; k * k];
        let mut b = vec![0.0; k];
        for i in 0..k {
            b[i] = dot(&self.df[i], f);
            for j in 0..=i {
                let v = dot(&self.df[i], &self.df[j]);
                a[i * k + j] = v;
                a[j * k + i] = v;
            }
        }
        let trace: f64 = (0..k).map(|i| a[i * k + i]).sum();
        if !(trace > 0.0 && trace.is_finite()) {
            return vec![0.0; k];
        }
        for i in 0..k {
            a[i * k + i] += 1e-12 * trace;
        }
        // Cholesky (a is symmetric positive definite after the ridge)
        for j in 0..k {
            let mut d = a[j * k + j];
            for p in 0..j {
                d -= a[j * k + p] * a[j * k + p];
            }
            if d <= 0.0 {
                return vec![0.0; k];
            }
            let d = d.sqrt();
            a[j * k + j] = d;
            for i in j + 1..k {
                let mut v = a[i * k + j];
                for p in 0..j {
                    v -= a[i * k + p] * a[j * k + p];
                }
                a[i * k + j] = v / d;
            }
        }
        for i in 0..k {
            let mut v = b[i];
            for p in 0..i {
                v -= a[i * k + p] * b[p];
            }
            b[i] = v / a[i * k + i];
        }
        for i in (0..k).rev() {
            let mut v = b[i];
            for p in i + 1..k {
                v -= a[p * k + i] * b[p];
            }
            b[i] = v / a[i * k + i];
        }
        b
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_linear_map_converges_in_at_most_its_dimension_plus_one_steps() {
        // T(x) = M x + c with a non-symmetric, barely contracting M
        let m = [[0.9, 0.3, 0.0], [-0.3, 0.8, 0.2], [0.1, 0.0, -0.95]];
        let c = [1.0, -2.0, 0.5];
        let t = |x: &[f64]| -> Vec<f64> {
            (0..3)
                .map(|i| (0..3).map(|j| m[i][j] * x[j]).sum::<f64>() + c[i])
                .collect()
        };
        let mut a = Anderson::new(5);
        let mut x = vec![0.0; 3];
        for _ in 0..5 {
            let y = t(&x);
            x = a.next(&x, &y);
        }
        let r: f64 = t(&x).iter().zip(&x).map(|(y, x)| (y - x).abs()).sum();
        assert!(r < 1e-10, "{r:e}");
        // the plain iteration is nowhere near after as many steps
        let mut p = vec![0.0; 3];
        for _ in 0..5 {
            p = t(&p);
        }
        let rp: f64 = t(&p).iter().zip(&p).map(|(y, x)| (y - x).abs()).sum();
        assert!(rp > 1e-2, "{rp:e}");
    }

    #[test]
    fn depth_zero_is_the_plain_iteration() {
        let mut a = Anderson::new(0);
        let y = a.next(&[1.0, 2.0], &[3.0, 5.0]);
        assert_eq!(y, vec![3.0, 5.0]);
        let y2 = a.next(&y, &[4.0, 4.0]);
        assert_eq!(y2, vec![4.0, 4.0]);
    }
}
