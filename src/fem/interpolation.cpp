/// Q1~/Q0 interpolation and discrete error norms (interpolation.hpp).
#include "fem/interpolation.hpp"

#include <cmath>

#include "core/error.hpp"
#include "fem/element_loop.hpp"
#include "fem/q1t_assembly.hpp"

namespace tumble::fem {

namespace {

void check_size(const linalg::Vector& v, Index n, const char* what) {
  if (static_cast<Index>(v.size()) != n)
    throw core::Error(std::string(what) + ": vector size does not match the mesh");
}

double ordered_sum(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return s;
}

/// Sum over the elements of element_part(cache, e), each element's part computed in parallel
/// and summed in element order (so the result does not depend on the thread count).
template <class ElementPart>
double element_integral(const mesh::MeshLevel& m, int gauss, bool gradients,
                        ElementPart element_part) {
  std::vector<double> part(m.num_elements());
  for_each_element(m, gauss, gradients,
                   [&](ElementScratch& st, Index e) { part[e] = element_part(st.cache, e); });
  return ordered_sum(part);
}

}  // namespace

linalg::Vector interpolate_q1t(const mesh::MeshLevel& m, const ScalarFunction& u) {
  const Index nf = m.num_faces();
  linalg::Vector out(nf);
#pragma omp parallel if (nf >= kParallelMin)
  {
    FacePoints fp;
#pragma omp for schedule(static)
    for (Index f = 0; f < nf; ++f) {
      std::array<Vec3, 4> v;
      for (int k = 0; k < 4; ++k) v[k] = m.vertices[m.face_vertices[f][k]];
      face_points(v, fp);
      double s = 0.0;
      for (int q = 0; q < kFacePoints; ++q) s += fp.w[q] * u(fp.x[q]);
      out[f] = s / fp.area;
    }
  }
  return out;
}

linalg::Vector interpolate_q0(const mesh::MeshLevel& m, const ScalarFunction& p) {
  linalg::Vector out(m.num_elements());
  for_each_element(m, kErrorGauss, false, [&](ElementScratch& st, Index e) {
    const ElementCache& c = st.cache;
    double s = 0.0;
    for (int q = 0; q < c.size(); ++q) s += c.jxw(q) * p(c.x(q));
    out[e] = s / st.volume;
  });
  return out;
}

double l2_error_q1t(const mesh::MeshLevel& m, const linalg::Vector& uh, const ScalarFunction& u) {
  check_size(uh, m.num_faces(), "l2_error_q1t");
  return std::sqrt(element_integral(m, kErrorGauss, false, [&](const ElementCache& c, Index e) {
    const auto& faces = m.elem_faces[e];
    double s = 0.0;
    for (int q = 0; q < c.size(); ++q) {
      double v = -u(c.x(q));
      for (int i = 0; i < 6; ++i) v += uh[faces[i]] * c.phi(q)[i];
      s += c.jxw(q) * v * v;
    }
    return s;
  }));
}

double h1_error_q1t(const mesh::MeshLevel& m, const linalg::Vector& uh,
                    const VectorFunction& grad_u) {
  check_size(uh, m.num_faces(), "h1_error_q1t");
  return std::sqrt(element_integral(m, kErrorGauss, true, [&](const ElementCache& c, Index e) {
    const auto& faces = m.elem_faces[e];
    double s = 0.0;
    for (int q = 0; q < c.size(); ++q) {
      Vec3 g = -grad_u(c.x(q));
      for (int i = 0; i < 6; ++i) g += uh[faces[i]] * c.grad(q)[i];
      s += c.jxw(q) * core::dot(g, g);
    }
    return s;
  }));
}

double l2_error_q0(const mesh::MeshLevel& m, const linalg::Vector& ph, const ScalarFunction& p) {
  check_size(ph, m.num_elements(), "l2_error_q0");
  return std::sqrt(element_integral(m, kErrorGauss, false, [&](const ElementCache& c, Index e) {
    double s = 0.0;
    for (int q = 0; q < c.size(); ++q) {
      const double v = ph[e] - p(c.x(q));
      s += c.jxw(q) * v * v;
    }
    return s;
  }));
}

double integral_q1t(const mesh::MeshLevel& m, const linalg::Vector& uh) {
  check_size(uh, m.num_faces(), "integral_q1t");
  return element_integral(m, kLumpedGauss, false, [&](const ElementCache& c, Index e) {
    const auto& faces = m.elem_faces[e];
    double s = 0.0;
    for (int q = 0; q < c.size(); ++q)
      for (int i = 0; i < 6; ++i) s += c.jxw(q) * uh[faces[i]] * c.phi(q)[i];
    return s;
  });
}

}  // namespace tumble::fem
