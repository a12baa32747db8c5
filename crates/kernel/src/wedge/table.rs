//! The tables of `K_*` on a grid that [`super::Wedge::k_star_grid_factored`] returns.

use super::proxy::Proxy;
use crate::par::Par;

/// `K_*(radii[i], radii[j], dz[l])` for all `i, j, l`.
#[derive(Debug, Clone, PartialEq)]
pub struct KStarTable {
    /// Radial nodes (distances from the edge).
    pub radii: Vec<f64>,
    /// Offsets along the edge.
    pub dz: Vec<f64>,
    /// Values, index `(i * radii.len() + j) * dz.len() + l`.
    pub values: Vec<f64>,
}

/// `K_*` on a grid as [`super::Wedge::k_star_grid_factored`] computed it.
#[derive(Debug, Clone, PartialEq)]
pub enum KStarGrid {
    /// Every value evaluated directly.
    Dense(KStarTable),
    /// The radial Chebyshev proxy, `L D_l L^T` per `dz[l]`.
    Chebyshev(ChebyshevTable),
}

/// `K_*(radii[a], radii[b], dz[l]) = sum_pq L_p(radii[a]) D_l[p][q]
/// L_q(radii[b])`: `D_l` the values at `n` Chebyshev radii, `L` the
/// barycentric Lagrange basis.
#[derive(Debug, Clone, PartialEq)]
pub struct ChebyshevTable {
    /// Radial nodes of the grid (distances from the edge).
    pub radii: Vec<f64>,
    /// Offsets along the edge.
    pub dz: Vec<f64>,
    pub(super) proxy: Proxy,
}

impl ChebyshevTable {
    /// Number `n` of Chebyshev radii.
    pub fn degree(&self) -> usize {
        self.proxy.nodes.len()
    }

    /// The Chebyshev radii.
    pub fn nodes(&self) -> &[f64] {
        &self.proxy.nodes
    }

    /// `L_p(radii[a])` at `a n + p` (a row is exactly a unit vector where
    /// `radii[a]` is a node).
    pub fn lagrange(&self) -> &[f64] {
        &self.proxy.lagrange
    }

    /// `D_l[p][q] = K_*(nodes[p], nodes[q], dz[l])` at `(p n + q) dz.len() + l`.
    pub fn values(&self) -> &[f64] {
        &self.proxy.values
    }

    /// Add row `a` of the interpolated table, `K_*(radii[a], radii[b], dz[l])`
    /// at `b dz.len() + l`, to `row` (length `radii.len() dz.len()`, zeroed by
    /// the caller): bit for bit the values of [`ChebyshevTable::to_table`].
    pub fn add_row(&self, a: usize, row: &mut [f64]) {
        assert_eq!(row.len(), self.radii.len() * self.dz.len());
        self.proxy.add_row(a, row);
    }

    /// The interpolated table; `Par::Seq` and `Par::Rayon` agree exactly.
    pub fn to_table(&self, par: Par) -> KStarTable {
        KStarTable {
            radii: self.radii.clone(),
            dz: self.dz.clone(),
            values: self.proxy.interpolate(par),
        }
    }
}

impl KStarTable {
    /// `K_*(radii[i], radii[j], dz[l])`.
    #[inline]
    pub fn get(&self, i: usize, j: usize, l: usize) -> f64 {
        self.values[(i * self.radii.len() + j) * self.dz.len() + l]
    }
}
