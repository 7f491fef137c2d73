//! Global dofs, sparse assembly and the sparse Cholesky solve (faer), with the symbolic
//! factorisation kept while the sparsity pattern is unchanged.

use crate::numerics::Factorization;
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, CholeskySymbolicParams, LltRef, SymbolicCholesky,
    SymmetricOrdering,
};
use faer::sparse::linalg::{amd, SupernodalThreshold};
use faer::sparse::{
    Argsort, Pair, SparseColMat, SparseColMatRef, SymbolicSparseColMat, SymbolicSparseColMatRef,
    Triplet,
};
use faer::{Conj, MatMut, Par, Side};

/// Global numbering of the velocity dofs; constrained dofs carry a prescribed value instead.
#[derive(Debug, Clone)]
pub struct DofMap {
    pub index: Vec<[Option<usize>; 2]>,
    pub prescribed: Vec<[f64; 2]>,
    pub n: usize,
}

impl DofMap {
    /// `constraint(node, component)` returns the prescribed value of a constrained dof.
    pub fn new(nodes: usize, constraint: impl Fn(usize, usize) -> Option<f64>) -> DofMap {
        let mut index = vec![[None; 2]; nodes];
        let mut prescribed = vec![[0.0; 2]; nodes];
        let mut n = 0;
        for i in 0..nodes {
            for c in 0..2 {
                match constraint(i, c) {
                    Some(v) => prescribed[i][c] = v,
                    None => {
                        index[i][c] = Some(n);
                        n += 1;
                    }
                }
            }
        }
        DofMap {
            index,
            prescribed,
            n,
        }
    }

    /// Nodal vector (node-major, two components) from the solution of the free dofs.
    pub fn expand(&self, free: &[f64]) -> Vec<[f64; 2]> {
        (0..self.index.len())
            .map(|i| {
                let mut v = self.prescribed[i];
                for c in 0..2 {
                    if let Some(k) = self.index[i][c] {
                        v[c] = free[k];
                    }
                }
                v
            })
            .collect()
    }
}

/// Triplets and right-hand side of one linear system.
pub struct Assembler<'a> {
    pub map: &'a DofMap,
    pub triplets: Vec<Triplet<usize, usize, f64>>,
    pub rhs: Vec<f64>,
}

impl<'a> Assembler<'a> {
    pub fn new(map: &'a DofMap, expected_entries: usize) -> Self {
        Assembler {
            map,
            triplets: Vec::with_capacity(expected_entries),
            rhs: vec![0.0; map.n],
        }
    }

    /// Adds an element matrix (12×12, local dof 2a + c) and load on the element's nodes;
    /// prescribed dofs move their column to the right-hand side.
    pub fn add_element(&mut self, nodes: &[usize; 6], ke: &[[f64; 12]; 12], fe: &[f64; 12]) {
        for a in 0..12 {
            let Some(i) = self.map.index[nodes[a / 2]][a % 2] else {
                continue;
            };
            self.rhs[i] += fe[a];
            for b in 0..12 {
                let (nb, cb) = (nodes[b / 2], b % 2);
                match self.map.index[nb][cb] {
                    Some(j) => {
                        if j <= i {
                            self.triplets.push(Triplet::new(i, j, ke[a][b]));
                        }
                    }
                    None => self.rhs[i] -= ke[a][b] * self.map.prescribed[nb][cb],
                }
            }
        }
    }

    /// Adds `k` to the diagonal of a node's component (contact, friction).
    pub fn add_diagonal(&mut self, node: usize, c: usize, k: f64) {
        if let Some(i) = self.map.index[node][c] {
            self.triplets.push(Triplet::new(i, i, k));
        }
    }

    /// Adds a nodal load.
    pub fn add_load(&mut self, node: usize, c: usize, f: f64) {
        if let Some(i) = self.map.index[node][c] {
            self.rhs[i] += f;
        }
    }
}

/// The lower-triangle sparsity pattern of one mesh's system, built once per mesh from the
/// dofs each element couples; assemblies then add straight into a value array in this
/// pattern's order (`slot`), with no triplets, sort or copy per step.
///
/// The pattern is stored in a fill-reducing order (approximate minimum degree, computed once
/// here), so that a factorisation needs no permutation of the matrix; callers see their own
/// numbering only (`slot`, `diag_slot`, and the solves' right-hand sides and solutions).
#[derive(Debug)]
pub struct SlotPattern {
    matrix: SymbolicSparseColMat<usize>,
    /// The slot of each diagonal entry, by the caller's index.
    diag: Vec<usize>,
    /// The stored index of each of the caller's.
    renumber: Vec<usize>,
}

/// The lower-triangle pattern (row ≥ column) of the cliques, in CSC form, the rows of each
/// column sorted: each index's column gathered from the cliques that hold it, a member seen
/// twice (an edge shared by two elements) dropped by a marker, so that no pair is stored
/// twice nor sorted with its repeats.
fn lower_pattern<'a>(
    n: usize,
    cliques: impl Iterator<Item = &'a [usize]> + Clone,
    renumber: &[usize],
) -> (Vec<usize>, Vec<usize>) {
    // the cliques holding each index (CSR: `holding[first[i]..first[i + 1]]`)
    let mut first = vec![0usize; n + 1];
    for c in cliques.clone() {
        for &i in c {
            first[i + 1] += 1;
        }
    }
    for i in 0..n {
        first[i + 1] += first[i];
    }
    let mut next = first.clone();
    let mut holding = vec![0usize; first[n]];
    let members: Vec<&[usize]> = cliques.collect();
    for (k, c) in members.iter().enumerate() {
        for &i in c.iter() {
            holding[next[i]] = k;
            next[i] += 1;
        }
    }
    // each index's rows below its diagonal, by the caller's numbering, one slice per index
    // of one array (`rows[start[i]..start[i + 1]]`, sorted)
    let mut marker = vec![usize::MAX; n];
    let mut start = Vec::with_capacity(n + 1);
    let mut rows: Vec<usize> = Vec::with_capacity(first[n]);
    start.push(0);
    for i in 0..n {
        let col = renumber[i];
        let begin = rows.len();
        rows.push(col);
        marker[i] = i;
        for &k in &holding[first[i]..first[i + 1]] {
            for &j in members[k] {
                if marker[j] != i && renumber[j] > col {
                    marker[j] = i;
                    rows.push(renumber[j]);
                }
            }
        }
        rows[begin..].sort_unstable();
        start.push(rows.len());
    }
    // laid out by stored column
    let mut by_column: Vec<usize> = vec![0; n];
    for i in 0..n {
        by_column[renumber[i]] = i;
    }
    let mut col_ptr = Vec::with_capacity(n + 1);
    col_ptr.push(0);
    let mut row_idx = Vec::with_capacity(rows.len());
    for &i in &by_column {
        row_idx.extend_from_slice(&rows[start[i]..start[i + 1]]);
        col_ptr.push(row_idx.len());
    }
    (col_ptr, row_idx)
}

/// The lower-triangle pattern (`col_ptr`, `row_idx`, rows sorted) with index i renumbered
/// `renumber[i]`: each entry moved to the column of its smaller new index, every column's rows
/// sorted. The same pattern `lower_pattern` builds from the cliques under `renumber`, from the
/// entries once each instead of the cliques' repeats.
fn renumbered_lower(
    col_ptr: &[usize],
    row_idx: &[usize],
    renumber: &[usize],
) -> (Vec<usize>, Vec<usize>) {
    let n = renumber.len();
    let entries = || {
        (0..n).flat_map(move |j| {
            row_idx[col_ptr[j]..col_ptr[j + 1]].iter().map(move |&i| {
                let (ri, rj) = (renumber[i], renumber[j]);
                (ri.max(rj), ri.min(rj))
            })
        })
    };
    let mut new_ptr = vec![0usize; n + 1];
    for (_, c) in entries() {
        new_ptr[c + 1] += 1;
    }
    for c in 0..n {
        new_ptr[c + 1] += new_ptr[c];
    }
    let mut next = new_ptr.clone();
    let mut new_rows = vec![0usize; row_idx.len()];
    for (r, c) in entries() {
        new_rows[next[c]] = r;
        next[c] += 1;
    }
    for c in 0..n {
        new_rows[new_ptr[c]..new_ptr[c + 1]].sort_unstable();
    }
    (new_ptr, new_rows)
}

impl SlotPattern {
    /// The pattern of an `n` × `n` system whose every clique (the free dofs of one element)
    /// couples all its members, in a fill-reducing order.
    pub fn from_cliques<'a>(
        n: usize,
        cliques: impl Iterator<Item = &'a [usize]> + Clone,
    ) -> SlotPattern {
        let identity: Vec<usize> = (0..n).collect();
        let (col_ptr, row_idx) = lower_pattern(n, cliques, &identity);
        let plain = SymbolicSparseColMat::new_checked(n, n, col_ptr, None, row_idx);
        let (mut fwd, mut inv) = (vec![0usize; n], vec![0usize; n]);
        let mut scratch = MemBuffer::new(amd::order_scratch::<usize>(n, plain.row_idx().len()));
        let ordered = amd::order(
            &mut fwd,
            &mut inv,
            plain.as_ref(),
            amd::Control::default(),
            MemStack::new(&mut scratch),
        )
        .is_ok();
        // without an order (the ordering refused the pattern) the factorisation still works
        let renumber = if ordered { inv } else { identity };
        let (col_ptr, row_idx) = renumbered_lower(plain.col_ptr(), plain.row_idx(), &renumber);
        let diag = renumber.iter().map(|&r| col_ptr[r]).collect();
        let matrix = SymbolicSparseColMat::new_checked(n, n, col_ptr, None, row_idx);
        SlotPattern {
            matrix,
            diag,
            renumber,
        }
    }

    /// Stored entries (the length of a value array).
    pub fn nnz(&self) -> usize {
        self.matrix.row_idx().len()
    }

    /// The slot of the symmetric entry (i, j) = (j, i) (None outside the pattern).
    pub fn slot(&self, i: usize, j: usize) -> Option<usize> {
        let (ri, rj) = (self.renumber[i], self.renumber[j]);
        let (row, col) = (ri.max(rj), ri.min(rj));
        let (lo, hi) = (self.matrix.col_ptr()[col], self.matrix.col_ptr()[col + 1]);
        self.matrix.row_idx()[lo..hi]
            .binary_search(&row)
            .ok()
            .map(|k| lo + k)
    }

    /// The slots of every element's entries at once: element k's entry (a, b) of its local
    /// dofs `dofs[k]` is `slot(dofs[k][a], dofs[k][b])` where both are dofs and
    /// `dofs[k][b] ≤ dofs[k][a]` (the caller's numbering), `u32::MAX` otherwise. One pass per
    /// stored column scatters its rows' slots into a dense array, then reads every element
    /// entry of that column from it: no search per entry. `NN` is `N`².
    pub fn element_slots<const N: usize, const NN: usize>(
        &self,
        dofs: &[[Option<usize>; N]],
    ) -> Vec<[u32; NN]> {
        assert_eq!(NN, N * N, "element_slots: NN = N²");
        let n = self.renumber.len();
        // the (element, local dof) pairs of each stored column (CSR: `holders[first[c]..]`)
        let mut first = vec![0usize; n + 1];
        for &i in dofs.iter().flatten().flatten() {
            first[self.renumber[i] + 1] += 1;
        }
        for c in 0..n {
            first[c + 1] += first[c];
        }
        let mut next = first.clone();
        let mut holders = vec![(0usize, 0usize); first[n]];
        for (k, g) in dofs.iter().enumerate() {
            for (a, i) in g.iter().enumerate() {
                if let Some(i) = *i {
                    let c = self.renumber[i];
                    holders[next[c]] = (k, a);
                    next[c] += 1;
                }
            }
        }
        let (col_ptr, row_idx) = (self.matrix.col_ptr(), self.matrix.row_idx());
        let mut out = vec![[u32::MAX; NN]; dofs.len()];
        let mut position = vec![u32::MAX; n];
        for c in 0..n {
            for s in col_ptr[c]..col_ptr[c + 1] {
                position[row_idx[s]] = s as u32;
            }
            for &(k, a) in &holders[first[c]..first[c + 1]] {
                let g = &dofs[k];
                let i = g[a].expect("a holder is a dof");
                for (b, j) in g.iter().enumerate() {
                    // the pair is stored in the column of its smaller stored index
                    let Some(j) = *j else { continue };
                    if self.renumber[j] < c {
                        continue;
                    }
                    let ab = if j <= i { N * a + b } else { N * b + a };
                    out[k][ab] = position[self.renumber[j]];
                }
            }
        }
        out
    }

    /// The slot of diagonal entry i.
    pub fn diag_slot(&self, i: usize) -> usize {
        self.diag[i]
    }

    /// y = A x in the stored order, for the symmetric A stored as its lower triangle in
    /// `values`.
    fn symmetric_product(&self, values: &[f64], x: &[f64]) -> Vec<f64> {
        let (col_ptr, row_idx) = (self.matrix.col_ptr(), self.matrix.row_idx());
        let mut y = vec![0.0; x.len()];
        for j in 0..x.len() {
            for k in col_ptr[j]..col_ptr[j + 1] {
                let i = row_idx[k];
                y[i] += values[k] * x[j];
                if i != j {
                    y[j] += values[k] * x[i];
                }
            }
        }
        y
    }
}

/// Failure of the linear solve.
#[derive(Debug, Clone, PartialEq)]
pub struct SolveError(pub String);

/// The sparse library's selection threshold of a Cholesky variant.
fn threshold(kind: Factorization) -> SupernodalThreshold {
    match kind {
        Factorization::Auto => SupernodalThreshold::AUTO,
        Factorization::Simplicial => SupernodalThreshold::FORCE_SIMPLICIAL,
        Factorization::Supernodal => SupernodalThreshold::FORCE_SUPERNODAL,
    }
}

/// Sparse Cholesky (lower triangle) with the analysis kept.
///
/// Two levels of reuse: the assembly pattern (the sequence of triplet positions, mapped once
/// to the compressed columns by faer's argsort, so a step with the same sequence only sums
/// values) and the symbolic factorisation with its buffers (kept while the compressed pattern
/// is the one it was computed for, whatever produced it).
#[derive(Default)]
pub struct CholeskySolver {
    pattern: Option<Pattern>,
    factor: Option<Factor>,
    /// The Cholesky variant of the next symbolic factorisation.
    pub kind: Factorization,
    /// Numeric factorisations done, and symbolic ones.
    pub numeric_count: usize,
    pub symbolic_count: usize,
    /// Wall time (s) of the factorisations (symbolic and numeric) and of the solves.
    pub factorization_s: f64,
    pub solve_s: f64,
    /// Refine each solution once and record the forward-error estimate.
    pub refine: bool,
    /// Largest ‖δ‖∞/‖x‖∞ of the refinements since it was last reset (0 without refinement).
    pub forward_error_estimate: f64,
    /// Solve a system of the kept pattern first by conjugate gradients preconditioned with the
    /// kept factor (of an earlier matrix), factorising only when they do not converge.
    pub reuse: Option<FactorReuse>,
    /// Solves done by the preconditioned iteration (no factorisation), their iterations in
    /// all, and the iterations spent on attempts that fell back to a factorisation.
    pub reused_count: usize,
    pub cg_iterations: usize,
    pub cg_wasted_iterations: usize,
}

/// Conjugate gradients preconditioned by a kept Cholesky factor: a matrix that changed little
/// since its factorisation solves in a few iterations, each a product and two triangular
/// solves, instead of a new factorisation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FactorReuse {
    /// Iterations before the attempt is given up and the matrix factorised anew.
    pub max_iterations: usize,
    /// Converged when the last update ‖α p‖∞ is below this fraction of ‖x‖∞: with a
    /// preconditioner close to the matrix the iteration contracts fast and the last update
    /// bounds the error left (the forward-error estimate of the factorised solve's refinement).
    pub tolerance: f64,
}

/// y = A x for the symmetric A given by its lower-triangle `triplets` (duplicates summed).
fn triplet_product(triplets: &[Triplet<usize, usize, f64>], x: &[f64]) -> Vec<f64> {
    let mut y = vec![0.0; x.len()];
    for t in triplets {
        y[t.row] += t.val * x[t.col];
        if t.row != t.col {
            y[t.col] += t.val * x[t.row];
        }
    }
    y
}

/// The triplet positions of the last assembly and their map to the compressed matrix.
struct Pattern {
    positions: Vec<(usize, usize)>,
    matrix: SymbolicSparseColMat<usize>,
    argsort: Argsort<usize>,
}

/// The transpose of a square pattern (the upper triangle of a symmetric matrix stored by its
/// lower one), rows sorted in each column.
fn transpose(a: SymbolicSparseColMatRef<'_, usize>) -> SymbolicSparseColMat<usize> {
    let n = a.ncols();
    let mut counts = vec![0usize; n + 1];
    for &i in a.row_idx() {
        counts[i + 1] += 1;
    }
    for j in 0..n {
        counts[j + 1] += counts[j];
    }
    let col_ptr = counts.clone();
    let mut next = counts;
    let mut row_idx = vec![0usize; a.row_idx().len()];
    for j in 0..n {
        for i in a.row_idx_of_col(j) {
            row_idx[next[i]] = j;
            next[i] += 1;
        }
    }
    SymbolicSparseColMat::new_checked(n, n, col_ptr, None, row_idx)
}

/// The symbolic factorisation of one compressed pattern, the numeric factor's values and the
/// scratch space of a factorisation and a solve, allocated once for the pattern.
struct Factor {
    /// Analysed in the given order (no fill-reducing permutation of its own).
    preordered: bool,
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
    symbolic: SymbolicCholesky<usize>,
    values: Vec<f64>,
    scratch: MemBuffer,
}

impl Factor {
    fn new(
        a: SymbolicSparseColMatRef<'_, usize>,
        kind: Factorization,
        ordering: SymmetricOrdering<'_, usize>,
    ) -> Result<Factor, SolveError> {
        let preordered = matches!(ordering, SymmetricOrdering::Identity);
        let params = CholeskySymbolicParams {
            supernodal_flop_ratio_threshold: threshold(kind),
            ..Default::default()
        };
        // the analysis of a pattern taken in its own order reads the upper triangle whatever
        // side it is told (with the lower one it builds a wrong elimination tree and the
        // supernodal factorisation indexes out of bounds): it is given the transpose of the
        // stored lower triangle; the numeric factorisations then take the lower triangle as
        // stored, with nothing permuted or copied
        let upper = preordered.then(|| transpose(a));
        let symbolic = match &upper {
            Some(u) => factorize_symbolic_cholesky(u.as_ref(), Side::Upper, ordering, params),
            None => factorize_symbolic_cholesky(a, Side::Lower, ordering, params),
        }
        .map_err(|e| SolveError(format!("symbolic factorisation: {e:?}")))?;
        let req = StackReq::any_of(&[
            symbolic.factorize_numeric_llt_scratch::<f64>(Par::Seq, Default::default()),
            symbolic.solve_in_place_scratch::<f64>(1, Par::Seq),
        ]);
        Ok(Factor {
            preordered,
            col_ptr: a.col_ptr().to_vec(),
            row_idx: a.row_idx().to_vec(),
            values: vec![0.0; symbolic.len_val()],
            symbolic,
            scratch: MemBuffer::try_new(req)
                .map_err(|_| SolveError("out of memory for the factorisation".into()))?,
        })
    }

    /// Whether this factor was analysed for the compressed pattern `a`.
    fn fits(&self, a: SymbolicSparseColMatRef<'_, usize>) -> bool {
        self.col_ptr == a.col_ptr() && self.row_idx == a.row_idx()
    }

    /// Factorises `a` (of the analysed pattern) into the kept values.
    fn factorize(&mut self, a: SparseColMatRef<'_, usize, f64>) -> Result<(), SolveError> {
        self.symbolic
            .factorize_numeric_llt::<f64>(
                &mut self.values,
                a,
                Side::Lower,
                Default::default(),
                Par::Seq,
                MemStack::new(&mut self.scratch),
                Default::default(),
            )
            .map_err(|e| {
                SolveError(format!(
                    "Cholesky factorisation failed (matrix not positive definite): {e:?}"
                ))
            })?;
        Ok(())
    }

    /// Solves with the last factorisation, in place.
    fn solve_in_place(&mut self, x: &mut [f64]) {
        let n = x.len();
        let llt = LltRef::<'_, usize, f64>::new(&self.symbolic, &self.values);
        let rhs = MatMut::from_column_major_slice_mut(x, n, 1);
        llt.solve_in_place_with_conj(Conj::No, rhs, Par::Seq, MemStack::new(&mut self.scratch));
    }
}

impl CholeskySolver {
    /// A solver factorising with the `kind` of Cholesky.
    pub fn of(kind: Factorization) -> CholeskySolver {
        CholeskySolver {
            kind,
            ..CholeskySolver::default()
        }
    }

    /// Solves the assembled system.
    pub fn solve(&mut self, asm: &Assembler<'_>) -> Result<Vec<f64>, SolveError> {
        self.solve_system(asm.map.n, &asm.triplets, &asm.rhs)
    }

    /// Solves the system of the last `solve` or `solve_system` for another right-hand side,
    /// with its factor and no refinement.
    pub fn solve_again(&mut self, rhs: &[f64]) -> Result<Vec<f64>, SolveError> {
        let clock = std::time::Instant::now();
        let factor = self
            .factor
            .as_mut()
            .ok_or_else(|| SolveError("no factorisation to solve with".into()))?;
        let mut out = rhs.to_vec();
        factor.solve_in_place(&mut out);
        self.solve_s += clock.elapsed().as_secs_f64();
        if !out.iter().all(|v| v.is_finite()) {
            return Err(SolveError("non-finite solution".into()));
        }
        Ok(out)
    }

    /// Solves the `n` × `n` system given by lower-triangle `triplets` (duplicates summed) and
    /// right-hand side `rhs`. A new pattern is analysed again unless its compressed form is
    /// the one the kept factor was analysed for.
    pub fn solve_system(
        &mut self,
        n: usize,
        triplets: &[Triplet<usize, usize, f64>],
        rhs: &[f64],
    ) -> Result<Vec<f64>, SolveError> {
        let same_positions = self.pattern.as_ref().is_some_and(|p| {
            p.positions.len() == triplets.len()
                && p.positions
                    .iter()
                    .zip(triplets)
                    .all(|(&(r, c), t)| r == t.row && c == t.col)
        });
        if !same_positions {
            let pairs: Vec<Pair<usize, usize>> =
                triplets.iter().map(|t| Pair::new(t.row, t.col)).collect();
            let (matrix, argsort) = SymbolicSparseColMat::try_new_from_indices(n, n, &pairs)
                .map_err(|e| SolveError(format!("sparse matrix: {e:?}")))?;
            self.pattern = Some(Pattern {
                positions: triplets.iter().map(|t| (t.row, t.col)).collect(),
                matrix,
                argsort,
            });
        }
        let pattern = self.pattern.as_ref().unwrap();
        let values: Vec<f64> = triplets.iter().map(|t| t.val).collect();
        let a = SparseColMat::new_from_argsort(pattern.matrix.clone(), &pattern.argsort, &values)
            .map_err(|e| SolveError(format!("sparse matrix: {e:?}")))?;
        self.factor_and_solve(a.as_ref(), rhs, SymmetricOrdering::Amd, |x| {
            triplet_product(triplets, x)
        })
    }

    /// Solves the system of `values` in `pattern`'s slots and right-hand side `rhs` (both
    /// in the caller's numbering, as the solution). The pattern is already in its
    /// fill-reducing order: the factorisation keeps it.
    pub fn solve_in_pattern(
        &mut self,
        pattern: &SlotPattern,
        values: &[f64],
        rhs: &[f64],
    ) -> Result<Vec<f64>, SolveError> {
        let mut b = vec![0.0; rhs.len()];
        for (i, &r) in pattern.renumber.iter().enumerate() {
            b[r] = rhs[i];
        }
        let a = SparseColMatRef::new(pattern.matrix.as_ref(), values);
        let x = self.factor_and_solve(a, &b, SymmetricOrdering::Identity, |x| {
            pattern.symmetric_product(values, x)
        })?;
        Ok(pattern.renumber.iter().map(|&r| x[r]).collect())
    }

    /// Factorises `a` (analysing it first when its pattern is not the kept factor's) and
    /// solves; with `refine`, estimates the forward error from one refinement with the
    /// residual r(x) = b − A x, A x = `product(x)`. With `reuse`, a matrix of the kept
    /// factor's pattern is first tried by the preconditioned iteration (`reused_solve`).
    fn factor_and_solve(
        &mut self,
        a: SparseColMatRef<'_, usize, f64>,
        rhs: &[f64],
        ordering: SymmetricOrdering<'_, usize>,
        product: impl Fn(&[f64]) -> Vec<f64>,
    ) -> Result<Vec<f64>, SolveError> {
        let residual_of =
            |x: &[f64]| -> Vec<f64> { rhs.iter().zip(product(x)).map(|(b, y)| b - y).collect() };
        let clock = std::time::Instant::now();
        let preordered = matches!(ordering, SymmetricOrdering::Identity);
        let fits = self
            .factor
            .as_ref()
            .is_some_and(|f| f.preordered == preordered && f.fits(a.symbolic()));
        if let (true, Some(reuse)) = (fits, self.reuse) {
            let factor = self.factor.as_mut().unwrap();
            match reused_solve(factor, rhs, &product, reuse) {
                Ok((x, iterations, estimate)) => {
                    self.reused_count += 1;
                    self.cg_iterations += iterations;
                    self.forward_error_estimate = self.forward_error_estimate.max(estimate);
                    self.solve_s += clock.elapsed().as_secs_f64();
                    return Ok(x);
                }
                Err(iterations) => self.cg_wasted_iterations += iterations,
            }
        }
        let clock = std::time::Instant::now();
        if !fits {
            self.factor = Some(Factor::new(a.symbolic(), self.kind, ordering)?);
            self.symbolic_count += 1;
        }
        let factor = self.factor.as_mut().unwrap();
        factor.factorize(a)?;
        self.numeric_count += 1;
        self.factorization_s += clock.elapsed().as_secs_f64();
        let clock = std::time::Instant::now();
        let mut out = rhs.to_vec();
        factor.solve_in_place(&mut out);
        if !out.iter().all(|v| v.is_finite()) {
            return Err(SolveError("non-finite solution".into()));
        }
        if self.refine {
            // one step of iterative refinement: r = b − A x, A δ = r; ‖δ‖∞/‖x‖∞ estimates the
            // forward error of x (≈ cond(A) ε for a backward-stable factorisation). δ is not
            // added: at the accepted level (≤ 1e-6) it changes nothing physical, while the
            // remesher's discrete decisions (touchdown, pockets, sheets) turn a 1e-9 change of
            // the velocities into ξ changes of 0.5-2 % for the mushy and splashing cases (two-
            // layer 36 %: 2.2606 → 2.2205; n = 9: 3.3875 → 3.4049): results stay those of the
            // unrefined solve, and that spread is the reproducibility of those cases under
            // round-off.
            let mut dx = residual_of(&out);
            factor.solve_in_place(&mut dx);
            let x_norm = out.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let dx_norm = dx.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let estimate = if x_norm > 0.0 { dx_norm / x_norm } else { 0.0 };
            self.forward_error_estimate = self.forward_error_estimate.max(estimate);
            if !estimate.is_finite() {
                return Err(SolveError("non-finite refinement of the solution".into()));
            }
        }
        self.solve_s += clock.elapsed().as_secs_f64();
        Ok(out)
    }
}

/// Conjugate gradients on A x = b (A x = `product(x)`), preconditioned by the kept factor of
/// an earlier matrix of the same pattern, from x₀ = 0: the solution, the iterations and the
/// last relative update, or the iterations spent when `reuse.max_iterations` did not reach
/// `reuse.tolerance` (or the iteration broke down: a direction of non-positive curvature).
fn reused_solve(
    factor: &mut Factor,
    b: &[f64],
    product: &impl Fn(&[f64]) -> Vec<f64>,
    reuse: FactorReuse,
) -> Result<(Vec<f64>, usize, f64), usize> {
    let dot = |u: &[f64], v: &[f64]| u.iter().zip(v).map(|(a, b)| a * b).sum::<f64>();
    let norm = |u: &[f64]| u.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let mut x = vec![0.0; b.len()];
    let mut r = b.to_vec();
    let mut z = r.clone();
    factor.solve_in_place(&mut z);
    let mut p = z.clone();
    let mut rz = dot(&r, &z);
    for k in 1..=reuse.max_iterations {
        let q = product(&p);
        let curvature = dot(&p, &q);
        if !(curvature > 0.0 && rz.is_finite()) {
            return Err(k);
        }
        let alpha = rz / curvature;
        for i in 0..x.len() {
            x[i] += alpha * p[i];
            r[i] -= alpha * q[i];
        }
        let update = alpha.abs() * norm(&p);
        let x_norm = norm(&x);
        if update <= reuse.tolerance * x_norm || x_norm == 0.0 {
            return Ok((x, k, if x_norm > 0.0 { update / x_norm } else { 0.0 }));
        }
        z.copy_from_slice(&r);
        factor.solve_in_place(&mut z);
        let rz_new = dot(&r, &z);
        let beta = rz_new / rz;
        rz = rz_new;
        for i in 0..p.len() {
            p[i] = z[i] + beta * p[i];
        }
    }
    Err(reuse.max_iterations)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Lower triangle of the n × n matrix with `diag` on the diagonal and −1 at each
    /// (i, j) of `off` (i > j): symmetric positive definite while every row holds fewer
    /// than `diag` off-diagonal entries.
    fn lower(n: usize, diag: f64, off: &[(usize, usize)]) -> Vec<Triplet<usize, usize, f64>> {
        let mut t: Vec<_> = (0..n).map(|i| Triplet::new(i, i, diag)).collect();
        t.extend(off.iter().map(|&(i, j)| Triplet::new(i, j, -1.0)));
        t
    }

    /// max_i |a_i − b_i|.
    fn max_difference(a: &[f64], b: &[f64]) -> f64 {
        a.iter()
            .zip(b)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    }

    /// ‖b − A x‖∞ for the lower-triangle triplets of A.
    fn residual_norm(t: &[Triplet<usize, usize, f64>], b: &[f64], x: &[f64]) -> f64 {
        max_difference(b, &triplet_product(t, x))
    }

    /// The latent defect of a factor kept by a mesh counter: two systems of the same size but
    /// different patterns (a chain, then an arrow) through one solver. Each is solved to
    /// round-off, the second with a factor analysed anew; new values on a kept pattern reuse
    /// the analysis, and each variant solves alike.
    #[test]
    fn a_new_pattern_of_the_same_size_is_analysed_anew() {
        let n = 8;
        let chain: Vec<_> = (1..n).map(|i| (i, i - 1)).collect();
        let arrow: Vec<_> = (1..n).map(|i| (i, 0)).collect();
        let b: Vec<f64> = (0..n).map(|i| 1.0 + i as f64).collect();
        for kind in [
            Factorization::Auto,
            Factorization::Simplicial,
            Factorization::Supernodal,
        ] {
            let mut solver = CholeskySolver {
                kind,
                ..CholeskySolver::default()
            };
            for (k, (off, diag)) in [(&chain, 4.0), (&arrow, 9.0), (&arrow, 10.0)]
                .into_iter()
                .enumerate()
            {
                let t = lower(n, diag, off);
                let x = solver.solve_system(n, &t, &b).unwrap();
                // round-off of a well-conditioned 8 × 8 system: a few ulps of |b| = 8
                assert!(residual_norm(&t, &b, &x) < 1e-13, "{kind:?}, system {k}");
            }
            assert_eq!(solver.symbolic_count, 2, "{kind:?}");
            assert_eq!(solver.numeric_count, 3, "{kind:?}");
        }
    }

    /// The gathered pattern is the set of the cliques' pairs and the diagonal, renumbered,
    /// each column's rows sorted and distinct: overlapping cliques (shared members, as
    /// elements share edges) under a scrambled numbering, against the pairs put in a set.
    #[test]
    fn the_lower_pattern_is_the_renumbered_set_of_clique_pairs() {
        let n = 40;
        let cliques: Vec<Vec<usize>> = (0..30)
            .map(|e| (0..6).map(|k| (7 * e + 3 * k * k + k) % n).collect())
            .map(|mut c: Vec<usize>| {
                c.sort_unstable();
                c.dedup();
                c
            })
            .collect();
        let renumber: Vec<usize> = (0..n).map(|i| (17 * i + 5) % n).collect();
        let (col_ptr, rows) = lower_pattern(n, cliques.iter().map(|c| c.as_slice()), &renumber);
        let mut expected = std::collections::BTreeSet::new();
        for i in 0..n {
            expected.insert((renumber[i], renumber[i]));
        }
        for c in &cliques {
            for &i in c {
                for &j in c {
                    let (ri, rj) = (renumber[i], renumber[j]);
                    expected.insert((ri.min(rj), ri.max(rj)));
                }
            }
        }
        let mut got = vec![];
        for col in 0..n {
            let column = &rows[col_ptr[col]..col_ptr[col + 1]];
            assert!(
                column.windows(2).all(|w| w[0] < w[1]),
                "column {col} sorted"
            );
            got.extend(column.iter().map(|&r| (col, r)));
        }
        assert_eq!(got, expected.into_iter().collect::<Vec<_>>());
        // the identity's pattern renumbered afterwards is the same pattern (`from_cliques`)
        let identity: Vec<usize> = (0..n).collect();
        let (plain_ptr, plain_rows) =
            lower_pattern(n, cliques.iter().map(|c| c.as_slice()), &identity);
        assert_eq!(
            renumbered_lower(&plain_ptr, &plain_rows, &renumber),
            (col_ptr, rows)
        );
    }

    /// A system assembled into its slot pattern (stored in a fill-reducing order) solves as
    /// the same system given as triplets: the renumbering is the pattern's own business.
    #[test]
    fn a_slot_pattern_solves_as_its_triplets() {
        let n = 12;
        // overlapping cliques like elements' (each couples 4 unknowns)
        let cliques: Vec<Vec<usize>> = (0..5)
            .map(|e| vec![2 * e, 2 * e + 1, 2 * e + 2, (3 * e + 7) % n])
            .collect();
        let pattern = SlotPattern::from_cliques(n, cliques.iter().map(|c| c.as_slice()));
        let mut values = vec![0.0; pattern.nnz()];
        let mut triplets = vec![];
        for i in 0..n {
            values[pattern.diag_slot(i)] += 10.0;
            triplets.push(Triplet::new(i, i, 10.0));
        }
        for c in &cliques {
            for &i in c {
                for &j in c {
                    if j < i {
                        let v = -0.5 - 0.01 * (i + j) as f64;
                        values[pattern.slot(i, j).unwrap()] += v;
                        triplets.push(Triplet::new(i, j, v));
                    }
                }
            }
        }
        let b: Vec<f64> = (0..n).map(|i| (i as f64).sin()).collect();
        let by_pattern = CholeskySolver::default()
            .solve_in_pattern(&pattern, &values, &b)
            .unwrap();
        let by_triplets = CholeskySolver::default()
            .solve_system(n, &triplets, &b)
            .unwrap();
        for (p, t) in by_pattern.iter().zip(&by_triplets) {
            // two factorisations of one well-conditioned system: round-off apart
            assert!((p - t).abs() < 1e-14, "{p} against {t}");
        }
        assert!(
            pattern.slot(0, 11).is_none(),
            "unknowns 0 and 11 share no clique"
        );
    }

    /// Every element's slots found at once are the slots `slot` finds entry by entry, with
    /// prescribed (absent) dofs and the caller's upper triangle left out.
    #[test]
    fn element_slots_are_the_slots_found_entry_by_entry() {
        let n = 40;
        let dofs: Vec<[Option<usize>; 4]> = (0..25)
            .map(|e| {
                std::array::from_fn(|a| {
                    let i = (7 * e + 11 * a + e * a) % (n + 3);
                    (i < n).then_some(i)
                })
            })
            .map(|mut g: [Option<usize>; 4]| {
                // no dof twice in one element
                for a in 1..4 {
                    if g[..a].contains(&g[a]) {
                        g[a] = None;
                    }
                }
                g
            })
            .collect();
        let cliques: Vec<Vec<usize>> = dofs
            .iter()
            .map(|g| g.iter().flatten().copied().collect())
            .collect();
        let pattern = SlotPattern::from_cliques(n, cliques.iter().map(|c| c.as_slice()));
        let slots: Vec<[u32; 16]> = pattern.element_slots(&dofs);
        let mut absent = 0;
        for (g, s) in dofs.iter().zip(&slots) {
            for ab in 0..16 {
                let expected = match (g[ab / 4], g[ab % 4]) {
                    (Some(i), Some(j)) if j <= i => pattern.slot(i, j).unwrap() as u32,
                    _ => u32::MAX,
                };
                assert_eq!(s[ab], expected, "entry {ab} of {g:?}");
                absent += usize::from(expected == u32::MAX);
            }
        }
        assert!(absent > 0 && absent < 16 * dofs.len());
    }

    /// A pattern of the size and shape of a mesh's (9-node cliques on a 20 × 20 grid of
    /// cells, 1681 unknowns: large enough for dense supernodes) solves to round-off in its own
    /// order with every Cholesky variant: the analysis of a pre-ordered pattern reads its
    /// upper triangle, and given the lower one the supernodal factorisation indexes out of
    /// bounds.
    #[test]
    fn a_preordered_mesh_sized_pattern_factorises_with_every_variant() {
        let side = 41;
        let n = side * side;
        let cliques: Vec<Vec<usize>> = (0..20)
            .flat_map(|a| (0..20).map(move |b| (a, b)))
            .map(|(a, b)| {
                (0..3)
                    .flat_map(|i| (0..3).map(move |j| (2 * a + i) * side + 2 * b + j))
                    .collect()
            })
            .collect();
        let pattern = SlotPattern::from_cliques(n, cliques.iter().map(|c| c.as_slice()));
        let mut values = vec![0.0; pattern.nnz()];
        for i in 0..n {
            values[pattern.diag_slot(i)] += 1.0;
        }
        for c in &cliques {
            for &i in c {
                values[pattern.diag_slot(i)] += 8.0;
                for &j in c {
                    if j < i {
                        values[pattern.slot(i, j).unwrap()] -= 1.0;
                    }
                }
            }
        }
        let b: Vec<f64> = (0..n).map(|i| (0.37 * i as f64).sin()).collect();
        for kind in [
            Factorization::Simplicial,
            Factorization::Supernodal,
            Factorization::Auto,
        ] {
            let mut solver = CholeskySolver::of(kind);
            let x = solver.solve_in_pattern(&pattern, &values, &b).unwrap();
            // the residual in the caller's numbering: A x from the slots
            let mut ax: Vec<f64> = (0..n)
                .map(|i| values[pattern.diag_slot(i)] * x[i])
                .collect();
            for i in 0..n {
                for j in 0..i {
                    if let Some(s) = pattern.slot(i, j) {
                        ax[i] += values[s] * x[j];
                        ax[j] += values[s] * x[i];
                    }
                }
            }
            let worst = max_difference(&ax, &b);
            // diagonally dominant (condition number ~ 10³): round-off is ~1e-13
            assert!(worst < 1e-10, "{kind:?}: residual {worst:e}");
            assert_eq!(solver.symbolic_count, 1);
        }
    }

    /// A kept factor of a nearby matrix solves by its conjugate gradients to the factorised
    /// solution, with no factorisation; a matrix far from it falls back to a factorisation,
    /// and its solution is the factorised one too.
    #[test]
    fn a_kept_factor_solves_a_nearby_matrix_by_conjugate_gradients() {
        let n = 40;
        let chain: Vec<_> = (1..n).map(|i| (i, i - 1)).collect();
        let b: Vec<f64> = (0..n).map(|i| (0.3 * i as f64).cos()).collect();
        let reuse = FactorReuse {
            max_iterations: 10,
            tolerance: 1e-12,
        };
        let mut solver = CholeskySolver {
            reuse: Some(reuse),
            ..CholeskySolver::default()
        };
        solver.solve_system(n, &lower(n, 4.0, &chain), &b).unwrap();
        assert_eq!((solver.numeric_count, solver.reused_count), (1, 0));
        // the diagonal changed at two unknowns (contact, a node crossing its melting band):
        // a rank-two change, converged in three iterations in exact arithmetic
        let mut near = lower(n, 4.0, &chain);
        near[5].val = 40.0;
        near[17].val = 4.5;
        let x = solver.solve_system(n, &near, &b).unwrap();
        assert_eq!((solver.numeric_count, solver.reused_count), (1, 1));
        assert!(
            solver.cg_iterations <= 4,
            "{} iterations",
            solver.cg_iterations
        );
        let direct = CholeskySolver::default()
            .solve_system(n, &near, &b)
            .unwrap();
        let gap = max_difference(&x, &direct);
        // the tolerance 1e-12 of |x| ≈ 0.3, and the round-off of both solves
        assert!(gap < 1e-12, "gap {gap:e}");
        // the diagonal scaled by 1, 31 or 61 in turn along the chain: a change of full rank
        // with a spread spectrum, which ten iterations do not resolve to 1e-12 (as the
        // penalty's moving geometry changes the flow matrix from one step to the next)
        let far: Vec<_> = lower(n, 4.0, &chain)
            .into_iter()
            .enumerate()
            .map(|(k, t)| {
                let v = if t.row == t.col {
                    t.val * (1.0 + 30.0 * (k % 3) as f64)
                } else {
                    t.val
                };
                Triplet::new(t.row, t.col, v)
            })
            .collect();
        let x = solver.solve_system(n, &far, &b).unwrap();
        assert_eq!(solver.numeric_count, 2, "the far matrix is factorised");
        assert!(solver.cg_wasted_iterations > 0);
        let direct = CholeskySolver::default().solve_system(n, &far, &b).unwrap();
        assert_eq!(x, direct, "after the fallback: the factorised solve itself");
    }
}
