/// Sparse kernels against memory bandwidth: y = A x (CsrMatrix::apply, and apply_multi for three
/// interleaved components), a fused damped-Jacobi sweep, an in-place symmetric SSOR sweep
/// (sequential, and with the smoothers' 16 row blocks), and one ILU(0) step with 16 row blocks
/// for one and three components (the momentum multigrid's smoother), next to a STREAM-like
/// copy and triad measured in the same run, with 1 and 2 OpenMP threads.
///
/// Matrices of the seed paper's size (about 2.5 million rows):
///  - "7pt": the 7-point Laplacian on a 136^3 vertex grid (2,515,456 rows, 7 per interior row);
///  - "11pt": the face-DoF pattern of the Q1~ element on the 80 x 80 x 128 box of the seed
///    paper (2,484,480 faces; an interior face couples to the 11 faces of its two elements),
///    faces numbered x-faces, y-faces, z-faces, each lexicographically.
/// Bandwidth counters count the minimal traffic, each array once: SpMV 12 nnz (values +
/// int32 columns) + 8 (n+1) (row pointers) + 8 n (x) + 8 n (y); a Jacobi sweep adds d, omega/a_ii
/// and the old iterate (12 nnz + 40 n); an SSOR sweep is two such passes. STREAM copy counts
/// 16 bytes per entry, triad 24 (no write-allocate), like STREAM, on arrays of at least four
/// times the last-level cache (stream_entries()). vs_copy = kernel GB/s divided
/// by the copy GB/s measured with the same thread count. The goal is vs_copy >= 0.7.
/// Sweep times are differences of k+1 and 1 steps over k (the first step from zero is cheaper).
#include <benchmark/benchmark.h>
#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <memory>
#include <vector>

#include "linalg/csr_matrix.hpp"
#include "linalg/vector_ops.hpp"
#include "solvers/ilu0.hpp"
#include "solvers/jacobi.hpp"
#include "solvers/solver_config.hpp"
#include "solvers/ssor.hpp"

namespace {

using tumble::linalg::CsrMatrix;
using tumble::linalg::CsrPattern;
using tumble::linalg::Index;
using tumble::linalg::Vector;

std::shared_ptr<CsrMatrix> finish(std::shared_ptr<CsrPattern> p, double diag, double off) {
  p->index_diagonal();
  auto a = std::make_shared<CsrMatrix>(p);
  const auto& q = a->pattern();
  for (Index i = 0; i < q.rows; ++i)
    for (std::int64_t k = q.row_ptr[i]; k < q.row_ptr[i + 1]; ++k)
      a->values()[k] = q.col[k] == i ? diag : off;
  return a;
}

std::shared_ptr<CsrMatrix> seven_point() {
  const Index m = 136;
  auto p = std::make_shared<CsrPattern>();
  p->rows = p->cols = m * m * m;
  p->row_ptr.reserve(static_cast<std::size_t>(p->rows) + 1);
  p->col.reserve(7 * static_cast<std::size_t>(p->rows));
  p->row_ptr.push_back(0);
  for (Index k = 0; k < m; ++k)
    for (Index j = 0; j < m; ++j)
      for (Index i = 0; i < m; ++i) {
        const Index id = i + m * (j + m * k);
        if (k > 0) p->col.push_back(id - m * m);
        if (j > 0) p->col.push_back(id - m);
        if (i > 0) p->col.push_back(id - 1);
        p->col.push_back(id);
        if (i + 1 < m) p->col.push_back(id + 1);
        if (j + 1 < m) p->col.push_back(id + m);
        if (k + 1 < m) p->col.push_back(id + m * m);
        p->row_ptr.push_back(static_cast<std::int64_t>(p->col.size()));
      }
  return finish(p, 6.0, -1.0);
}

/// Face-to-face coupling of the Q1~ element on an nx x ny x nz box of hexahedra.
std::shared_ptr<CsrMatrix> eleven_point() {
  const Index nx = 80, ny = 80, nz = 128;
  const Index nfx = (nx + 1) * ny * nz, nfy = nx * (ny + 1) * nz, nfz = nx * ny * (nz + 1);
  auto fx = [&](Index i, Index j, Index k) { return i + (nx + 1) * (j + ny * k); };
  auto fy = [&](Index i, Index j, Index k) { return nfx + i + nx * (j + (ny + 1) * k); };
  auto fz = [&](Index i, Index j, Index k) { return nfx + nfy + i + nx * (j + ny * k); };
  auto element_faces = [&](Index i, Index j, Index k, std::vector<Index>& out) {
    if (i < 0 || j < 0 || k < 0 || i >= nx || j >= ny || k >= nz) return;
    for (Index f :
         {fx(i, j, k), fx(i + 1, j, k), fy(i, j, k), fy(i, j + 1, k), fz(i, j, k), fz(i, j, k + 1)})
      out.push_back(f);
  };
  auto p = std::make_shared<CsrPattern>();
  p->rows = p->cols = nfx + nfy + nfz;
  p->row_ptr.reserve(static_cast<std::size_t>(p->rows) + 1);
  p->col.reserve(11 * static_cast<std::size_t>(p->rows));
  p->row_ptr.push_back(0);
  std::vector<Index> row;
  auto emit = [&](Index i, Index j, Index k, int dir) {
    row.clear();
    element_faces(i, j, k, row);  // the element on the + side
    element_faces(i - (dir == 0), j - (dir == 1), k - (dir == 2), row);  // and on the - side
    std::sort(row.begin(), row.end());
    row.erase(std::unique(row.begin(), row.end()), row.end());
    p->col.insert(p->col.end(), row.begin(), row.end());
    p->row_ptr.push_back(static_cast<std::int64_t>(p->col.size()));
  };
  for (Index k = 0; k < nz; ++k)
    for (Index j = 0; j < ny; ++j)
      for (Index i = 0; i <= nx; ++i) emit(i, j, k, 0);
  for (Index k = 0; k < nz; ++k)
    for (Index j = 0; j <= ny; ++j)
      for (Index i = 0; i < nx; ++i) emit(i, j, k, 1);
  for (Index k = 0; k <= nz; ++k)
    for (Index j = 0; j < ny; ++j)
      for (Index i = 0; i < nx; ++i) emit(i, j, k, 2);
  return finish(p, 11.0, -1.0);
}

const std::shared_ptr<CsrMatrix>& matrix(int which) {
  static std::shared_ptr<CsrMatrix> m7, m11;
  if (which == 7) {
    if (!m7) m7 = seven_point();
    return m7;
  }
  if (!m11) m11 = eleven_point();
  return m11;
}

double spmv_bytes(const CsrMatrix& a) {
  return 12.0 * static_cast<double>(a.pattern().nnz()) + 8.0 * (a.rows() + 1) + 16.0 * a.rows();
}

/// Entries per STREAM array: STREAM's rule of at least four times the last-level cache
/// (sysconf; this VM reports 508 MiB, so 2 GiB per array), and at least 160 MB.
std::size_t stream_entries() {
  static const std::size_t n = [] {
    const long llc = sysconf(_SC_LEVEL3_CACHE_SIZE);
    const std::size_t by_cache = llc > 0 ? 4 * static_cast<std::size_t>(llc) / 8 : 0;
    return std::max<std::size_t>(20'000'000, by_cache);
  }();
  return n;
}

/// Copy bandwidth in bytes/s for a thread count, measured once (for vs_copy).
double copy_rate(int threads) {
  static std::map<int, double> cache;
  if (auto it = cache.find(threads); it != cache.end()) return it->second;
  omp_set_num_threads(threads);
  Vector a(stream_entries(), 1.0), b(stream_entries(), 2.0);
  double best = 1e30;
  for (int rep = 0; rep < 10; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    tumble::linalg::copy(a, b);
    best = std::min(best,
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return cache[threads] = 16.0 * stream_entries() / best;
}

/// Runs `kernel` per iteration with manual timing and sets GB/s (and vs_copy if copy > 0).
template <class Kernel>
void timed(benchmark::State& state, double bytes, double copy, Kernel&& kernel) {
  double seconds = 0.0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    kernel();
    benchmark::ClobberMemory();
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    state.SetIterationTime(t);
    seconds += t;
  }
  const double rate = bytes * static_cast<double>(state.iterations()) / seconds;
  state.counters["GB/s"] = rate / 1e9;
  if (copy > 0.0) state.counters["vs_copy"] = rate / copy;
}

void BM_StreamCopy(benchmark::State& state) {
  omp_set_num_threads(static_cast<int>(state.range(0)));
  Vector a(stream_entries(), 1.0), b(stream_entries(), 2.0);
  timed(state, 16.0 * stream_entries(), 0.0, [&] { tumble::linalg::copy(a, b); });
}

/// STREAM-like read: sum of one vector (8 bytes per entry, no stores). Eight independent
/// partial sums per thread, so that the add latency does not limit it (one chain of adds caps
/// a core at about 8 bytes per add latency, near this machine's bandwidth; `omp simd` variants
/// were slower with g++ 12). SpMV and the smoother sweeps are mostly reads (matrix values,
/// indices, x), so this is their natural ceiling next to copy.
void BM_StreamRead(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  const double copy = copy_rate(threads);
  omp_set_num_threads(threads);
  Vector a(stream_entries(), 1.0);
  const auto n = static_cast<std::ptrdiff_t>(stream_entries());
  double sink = 0.0;
  timed(state, 8.0 * stream_entries(), copy, [&] {
    const double* ad = a.data();
    double s[8] = {};
#pragma omp parallel for schedule(static) reduction(+ : s[:8])
    for (std::ptrdiff_t i = 0; i < n / 8; ++i)
      for (int j = 0; j < 8; ++j) s[j] += ad[8 * i + j];
    for (const double x : s) sink += x;
  });
  benchmark::DoNotOptimize(sink);
}

void BM_StreamTriad(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  const double copy = copy_rate(threads);
  omp_set_num_threads(threads);
  Vector a(stream_entries(), 1.0), b(stream_entries(), 2.0), c(stream_entries(), 0.5);
  const auto n = static_cast<std::ptrdiff_t>(stream_entries());
  timed(state, 24.0 * stream_entries(), copy, [&] {
    double* ad = a.data();
    const double* bd = b.data();
    const double* cd = c.data();
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t i = 0; i < n; ++i) ad[i] = bd[i] + 3.0 * cd[i];
  });
}

void BM_Spmv(benchmark::State& state) {
  const int which = static_cast<int>(state.range(0)), threads = static_cast<int>(state.range(1));
  const CsrMatrix& a = *matrix(which);
  const double copy = copy_rate(threads);
  omp_set_num_threads(threads);
  Vector x(a.cols(), 1.0), y(a.rows(), 0.0);
  timed(state, spmv_bytes(a), copy, [&] { a.apply(x, y); });
  state.counters["rows"] = a.rows();
  state.counters["nnz_per_row"] = static_cast<double>(a.pattern().nnz()) / a.rows();
}

/// Time of k sweeps = T(k + 1 steps) - T(1 step), over k (manual timing).
template <class Smoother>
void sweep_bench(benchmark::State& state, Smoother& s, const Vector& d, double bytes, int threads,
                 int k) {
  const double copy = copy_rate(threads);
  omp_set_num_threads(threads);
  s.init_numeric();
  Vector c;
  double seconds = 0.0;
  for (auto _ : state) {
    s.set_fixed_steps(k + 1);
    const auto t0 = std::chrono::steady_clock::now();
    s.apply(c, d);
    const auto t1 = std::chrono::steady_clock::now();
    s.set_fixed_steps(1);
    s.apply(c, d);
    const auto t2 = std::chrono::steady_clock::now();
    const double t = (std::chrono::duration<double>(t1 - t0).count() -
                      std::chrono::duration<double>(t2 - t1).count()) /
                     k;
    state.SetIterationTime(std::max(t, 1e-9));
    seconds += std::max(t, 1e-9);
  }
  state.counters["GB/s"] = bytes * static_cast<double>(state.iterations()) / seconds / 1e9;
  state.counters["vs_copy"] = bytes * static_cast<double>(state.iterations()) / seconds / copy;
}

/// y = A x for the three velocity components at once (CsrMatrix::apply_multi, interleaved):
/// the matrix read once, 3 x and 3 y values per row.
void BM_SpmvMulti3(benchmark::State& state) {
  const int which = static_cast<int>(state.range(0)), threads = static_cast<int>(state.range(1));
  const CsrMatrix& a = *matrix(which);
  const double copy = copy_rate(threads);
  omp_set_num_threads(threads);
  Vector x(3 * static_cast<std::size_t>(a.cols()), 1.0), y(3 * static_cast<std::size_t>(a.rows()));
  const double bytes = spmv_bytes(a) + 2.0 * 16.0 * a.rows();  // 2 more x and y
  timed(state, bytes, copy, [&] { a.apply_multi(3, x, y, 1.0, 0.0); });
}

/// One ILU(0) smoothing step as the momentum multigrid applies it (16 row blocks, the default;
/// the factors on A's pattern), for `m` components (1: apply, 3: apply_multi). Minimal traffic:
/// the factors (values and columns, 12 nnz), row pointers, diagonal positions and 1/u_ii
/// (24 n), d (8 n m), and x written by the lower and read and rewritten by the upper solve
/// (16 n m).
void BM_Ilu0Step(benchmark::State& state) {
  const int which = static_cast<int>(state.range(0)), threads = static_cast<int>(state.range(1));
  const int m = static_cast<int>(state.range(2));
  const auto& a = matrix(which);
  tumble::solvers::Ilu0Solver ilu(a, nullptr, tumble::solvers::kDefaultSmootherBlocks);
  ilu.init_symbolic();
  ilu.init_numeric();
  const double copy = copy_rate(threads);
  omp_set_num_threads(threads);
  const auto n = static_cast<std::size_t>(a->rows());
  Vector d(n * static_cast<std::size_t>(m), 1.0), c;
  tumble::solvers::SolveReport r[3];
  const double bytes = 12.0 * static_cast<double>(a->pattern().nnz()) + 24.0 * n + 24.0 * n * m;
  timed(state, bytes, copy, [&] {
    if (m == 1)
      ilu.apply(c, d);
    else
      ilu.apply_multi(m, c, d, r);
  });
}

/// One SSOR sweep with the pressure smoother's 16 row blocks (threaded), against sequential
/// SSOR of BM_SsorSweep.
void BM_SsorBlockSweep(benchmark::State& state) {
  const int which = static_cast<int>(state.range(0)), threads = static_cast<int>(state.range(1));
  const auto& a = matrix(which);
  tumble::solvers::SsorSolver ssor(a, nullptr, 1.0, tumble::solvers::SsorVariant::symmetric,
                                   tumble::solvers::kDefaultSmootherBlocks);
  const Vector d(a->rows(), 1.0);
  sweep_bench(state, ssor, d, 2.0 * (spmv_bytes(*a) + 24.0 * a->rows()), threads, 2);
}

void BM_JacobiSweep(benchmark::State& state) {
  const int which = static_cast<int>(state.range(0)), threads = static_cast<int>(state.range(1));
  const auto& a = matrix(which);
  tumble::solvers::JacobiSolver jac(a, nullptr, 0.7);
  const Vector d(a->rows(), 1.0);
  sweep_bench(state, jac, d, spmv_bytes(*a) + 24.0 * a->rows(), threads, 4);
}

void BM_SsorSweep(benchmark::State& state) {
  const int which = static_cast<int>(state.range(0));
  const auto& a = matrix(which);
  tumble::solvers::SsorSolver ssor(a, nullptr, 1.0);
  const Vector d(a->rows(), 1.0);
  sweep_bench(state, ssor, d, 2.0 * (spmv_bytes(*a) + 24.0 * a->rows()), 1, 2);
}

}  // namespace

BENCHMARK(BM_StreamCopy)
    ->Arg(1)
    ->Arg(2)
    ->ArgName("threads")
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime();
BENCHMARK(BM_StreamRead)
    ->Arg(1)
    ->Arg(2)
    ->ArgName("threads")
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime();
BENCHMARK(BM_StreamTriad)
    ->Arg(1)
    ->Arg(2)
    ->ArgName("threads")
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime();
BENCHMARK(BM_Spmv)
    ->ArgsProduct({{7, 11}, {1, 2}})
    ->ArgNames({"points", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime();
BENCHMARK(BM_SpmvMulti3)
    ->ArgsProduct({{11}, {1, 2}})
    ->ArgNames({"points", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime();
BENCHMARK(BM_Ilu0Step)
    ->ArgsProduct({{11}, {1, 2}, {1, 3}})
    ->ArgNames({"points", "threads", "components"})
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime();
BENCHMARK(BM_SsorBlockSweep)
    ->ArgsProduct({{11}, {1, 2}})
    ->ArgNames({"points", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime()
    ->Iterations(5);
BENCHMARK(BM_JacobiSweep)
    ->ArgsProduct({{7, 11}, {1, 2}})
    ->ArgNames({"points", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime();
BENCHMARK(BM_SsorSweep)
    ->ArgsProduct({{7, 11}})
    ->ArgNames({"points"})
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime()
    ->Iterations(5);

BENCHMARK_MAIN();
