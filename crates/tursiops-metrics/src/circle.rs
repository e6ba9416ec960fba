//! Algebraic circle fit: Taubin's method (G. Taubin, IEEE PAMI 13(11), 1991), in the SVD
//! form given by N. Chernov ("Circular and linear regression", CRC 2010, sec. 5.10):
//! centre the data, scale `z = x^2 + y^2` about its mean, and take the right singular
//! vector of the smallest singular value of `[z', x, y]`. Nearly unbiased for arcs, where
//! the simple Kasa fit shrinks the radius.

use faer::Mat;

/// A fitted circle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Circle {
    /// Centre x, m.
    pub cx: f64,
    /// Centre y, m.
    pub cy: f64,
    /// Radius, m (infinite for collinear points).
    pub radius: f64,
    /// Root-mean-square geometric residual `| |p - c| - R |`, m.
    pub rms_residual: f64,
}

/// Fits a circle to the points `(x[i], y[i])`. Returns `None` for fewer than three points
/// or non-finite input; collinear points give an infinite radius.
#[must_use]
pub fn fit_circle(x: &[f64], y: &[f64]) -> Option<Circle> {
    let n = x.len().min(y.len());
    if n < 3 || x.iter().chain(y.iter()).any(|v| !v.is_finite()) {
        return None;
    }
    let nf = n as f64;
    let mx = x[..n].iter().sum::<f64>() / nf;
    let my = y[..n].iter().sum::<f64>() / nf;
    let z: Vec<f64> = (0..n)
        .map(|i| (x[i] - mx).powi(2) + (y[i] - my).powi(2))
        .collect();
    let zm = z.iter().sum::<f64>() / nf;
    if zm <= 0.0 {
        return None;
    }
    let z0 = 2.0 * zm.sqrt();
    // The right singular vectors of the n x 3 matrix A = [z', x, y] are the eigenvectors
    // of the 3 x 3 scatter matrix A^T A, accumulated here in one pass; its SVD (faer) gives
    // them sorted. (Working on the 3 x 3 matrix keeps faer off its wide SIMD kernels,
    // whose AVX state slowed every later scalar computation in the process fourfold.)
    let mut m = [[0.0f64; 3]; 3];
    for i in 0..n {
        let row = [(z[i] - zm) / z0, x[i] - mx, y[i] - my];
        for a in 0..3 {
            for b in 0..3 {
                m[a][b] += row[a] * row[b];
            }
        }
    }
    let scatter = Mat::<f64>::from_fn(3, 3, |a, b| m[a][b]);
    let svd = scatter.svd().ok()?;
    let v = svd.V();
    let (a1, a2, a3) = (v[(0, 2)] / z0, v[(1, 2)], v[(2, 2)]);
    let a4 = -zm * a1;
    if a1.abs() < 1e-300 {
        return Some(Circle {
            cx: f64::NAN,
            cy: f64::NAN,
            radius: f64::INFINITY,
            rms_residual: 0.0,
        });
    }
    let cx = -a2 / (2.0 * a1) + mx;
    let cy = -a3 / (2.0 * a1) + my;
    let radius = (a2 * a2 + a3 * a3 - 4.0 * a1 * a4).sqrt() / (2.0 * a1.abs());
    let rms = ((0..n)
        .map(|i| ((x[i] - cx).hypot(y[i] - cy) - radius).powi(2))
        .sum::<f64>()
        / nf)
        .sqrt();
    Some(Circle {
        cx,
        cy,
        radius,
        rms_residual: rms,
    })
}
