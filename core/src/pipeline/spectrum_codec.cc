// One shape's matcher data in the work directory (see spectrum_codec.h).
#include "cmaps/pipeline/spectrum_codec.h"

#include <cmath>
#include <cstdint>
#include <vector>

#include "absl/strings/str_cat.h"
#include "cmaps/base/status_macros.h"
#include "cmaps/store/byte_io.h"

namespace cmaps {
namespace {

constexpr char kMagic[4] = {'C', 'M', 'S', 'P'};
constexpr uint64_t kMaxOperators = 10000;

absl::Status Corrupt(absl::string_view what) {
  return absl::DataLossError(absl::StrCat("spectrum record: ", what));
}

void PutInts(ByteWriter& out, const std::vector<int>& values) {
  out.Put<uint64_t>(values.size());
  for (const int v : values) out.Put<int32_t>(v);
}

// Ints in [lo, hi).
absl::StatusOr<std::vector<int>> GetInts(ByteReader& in, int64_t lo, int64_t hi) {
  CMAPS_ASSIGN_OR_RETURN(const std::vector<int32_t> raw, in.GetVector<int32_t>());
  for (const int32_t v : raw) {
    if (v < lo || v >= hi) return Corrupt("id out of range");
  }
  return std::vector<int>(raw.begin(), raw.end());
}

// Column-major, any dense Eigen matrix of doubles or ints.
template <typename Matrix>
void PutMatrix(ByteWriter& out, const Matrix& m) {
  out.Put<uint64_t>(static_cast<uint64_t>(m.rows()));
  out.Put<uint64_t>(static_cast<uint64_t>(m.cols()));
  for (Eigen::Index c = 0; c < m.cols(); ++c) {
    for (Eigen::Index r = 0; r < m.rows(); ++r) out.Put(m(r, c));
  }
}

template <typename Matrix>
absl::StatusOr<Matrix> GetMatrix(ByteReader& in) {
  using Scalar = typename Matrix::Scalar;
  CMAPS_ASSIGN_OR_RETURN(const uint64_t rows, in.Get<uint64_t>());
  CMAPS_ASSIGN_OR_RETURN(const uint64_t cols, in.Get<uint64_t>());
  if (cols != 0 && rows > in.remaining() / sizeof(Scalar) / cols) {
    return Corrupt("matrix larger than the record");
  }
  if ((Matrix::ColsAtCompileTime != Eigen::Dynamic &&
       cols != static_cast<uint64_t>(Matrix::ColsAtCompileTime))) {
    return Corrupt("matrix of the wrong shape");
  }
  std::vector<Scalar> values;
  CMAPS_RETURN_IF_ERROR(in.GetArray(rows * cols, &values));
  if constexpr (std::is_floating_point_v<Scalar>) {
    for (const Scalar v : values) {
      if (!std::isfinite(v)) return Corrupt("non-finite value");
    }
  }
  Matrix m(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
  size_t at = 0;
  for (Eigen::Index c = 0; c < m.cols(); ++c) {
    for (Eigen::Index r = 0; r < m.rows(); ++r) m(r, c) = values[at++];
  }
  return m;
}

void PutSparse(ByteWriter& out, const Eigen::SparseMatrix<double>& s) {
  Eigen::SparseMatrix<double> m = s;
  m.makeCompressed();
  out.Put<uint64_t>(static_cast<uint64_t>(m.rows()));
  out.Put<uint64_t>(static_cast<uint64_t>(m.cols()));
  out.Put<uint64_t>(static_cast<uint64_t>(m.nonZeros()));
  out.PutArray(m.outerIndexPtr(), static_cast<size_t>(m.cols() + 1));
  out.PutArray(m.innerIndexPtr(), static_cast<size_t>(m.nonZeros()));
  out.PutArray(m.valuePtr(), static_cast<size_t>(m.nonZeros()));
}

absl::StatusOr<Eigen::SparseMatrix<double>> GetSparse(ByteReader& in, int64_t size) {
  CMAPS_ASSIGN_OR_RETURN(const uint64_t rows, in.Get<uint64_t>());
  CMAPS_ASSIGN_OR_RETURN(const uint64_t cols, in.Get<uint64_t>());
  CMAPS_ASSIGN_OR_RETURN(const uint64_t nnz, in.Get<uint64_t>());
  if (rows != static_cast<uint64_t>(size) || cols != static_cast<uint64_t>(size)) {
    return Corrupt("stiffness matrix of the wrong size");
  }
  using Index = Eigen::SparseMatrix<double>::StorageIndex;
  std::vector<Index> outer, inner;
  std::vector<double> values;
  CMAPS_RETURN_IF_ERROR(in.GetArray(cols + 1, &outer));
  CMAPS_RETURN_IF_ERROR(in.GetArray(nnz, &inner));
  CMAPS_RETURN_IF_ERROR(in.GetArray(nnz, &values));
  if (outer.front() != 0 || static_cast<uint64_t>(outer.back()) != nnz) {
    return Corrupt("stiffness column starts");
  }
  for (uint64_t c = 0; c < cols; ++c) {
    if (outer[c] > outer[c + 1]) return Corrupt("stiffness column starts");
  }
  for (uint64_t k = 0; k < nnz; ++k) {
    if (inner[k] < 0 || static_cast<uint64_t>(inner[k]) >= rows ||
        !std::isfinite(values[k])) {
      return Corrupt("stiffness entry");
    }
  }
  const Eigen::Map<const Eigen::SparseMatrix<double>> map(
      static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols),
      static_cast<Eigen::Index>(nnz), outer.data(), inner.data(), values.data());
  return Eigen::SparseMatrix<double>(map);
}

void PutSummary(ByteWriter& out, const LaplacianSummary& s) {
  for (const int64_t v :
       {s.num_vertices, s.num_component_vertices, s.num_component_faces, s.num_components,
        s.num_degenerate_faces, s.num_clamped_cotangents, s.num_mass_floored,
        s.num_faces_reoriented, s.num_non_manifold_edges}) {
    out.Put<int64_t>(v);
  }
  out.Put<uint8_t>(s.globally_flipped ? 1 : 0);
}

absl::StatusOr<LaplacianSummary> GetSummary(ByteReader& in) {
  LaplacianSummary s;
  for (int64_t* v :
       {&s.num_vertices, &s.num_component_vertices, &s.num_component_faces,
        &s.num_components, &s.num_degenerate_faces, &s.num_clamped_cotangents,
        &s.num_mass_floored, &s.num_faces_reoriented, &s.num_non_manifold_edges}) {
    CMAPS_ASSIGN_OR_RETURN(*v, in.Get<int64_t>());
  }
  CMAPS_ASSIGN_OR_RETURN(const uint8_t flipped, in.Get<uint8_t>());
  s.globally_flipped = flipped != 0;
  return s;
}

void PutOperators(ByteWriter& out, const std::vector<Eigen::MatrixXd>& ops) {
  out.Put<uint64_t>(ops.size());
  for (const Eigen::MatrixXd& op : ops) PutMatrix(out, op);
}

absl::StatusOr<std::vector<Eigen::MatrixXd>> GetOperators(ByteReader& in, int64_t size) {
  CMAPS_ASSIGN_OR_RETURN(const uint64_t count, in.Get<uint64_t>());
  if (count > kMaxOperators) return Corrupt("operator count");
  std::vector<Eigen::MatrixXd> ops;
  for (uint64_t k = 0; k < count; ++k) {
    CMAPS_ASSIGN_OR_RETURN(Eigen::MatrixXd op, GetMatrix<Eigen::MatrixXd>(in));
    if (op.rows() != size || op.cols() != size) return Corrupt("operator size");
    ops.push_back(std::move(op));
  }
  return ops;
}

absl::Status DecodeLaplacian(ByteReader& in, const Shape& shape, CotanLaplacian* l) {
  const int64_t nv = shape.mesh.num_vertices();
  CMAPS_ASSIGN_OR_RETURN(l->component_vertices, GetInts(in, 0, nv));
  const int64_t nc = static_cast<int64_t>(l->component_vertices.size());
  CMAPS_ASSIGN_OR_RETURN(l->vertex_to_component, GetInts(in, -1, nc));
  if (static_cast<int64_t>(l->vertex_to_component.size()) != nv) {
    return Corrupt("vertex-to-component size");
  }
  CMAPS_ASSIGN_OR_RETURN(l->faces, GetMatrix<Eigen::MatrixX3i>(in));
  if (l->faces.size() > 0 && (l->faces.minCoeff() < 0 || l->faces.maxCoeff() >= nc)) {
    return Corrupt("face id out of range");
  }
  CMAPS_ASSIGN_OR_RETURN(l->vertices, GetMatrix<Eigen::MatrixX3d>(in));
  if (l->vertices.rows() != nc) return Corrupt("component vertex count");
  CMAPS_ASSIGN_OR_RETURN(l->stiffness, GetSparse(in, nc));
  CMAPS_ASSIGN_OR_RETURN(const Eigen::MatrixXd mass, GetMatrix<Eigen::MatrixXd>(in));
  if (mass.rows() != nc || mass.cols() != 1) return Corrupt("mass size");
  l->mass = mass.col(0);
  CMAPS_ASSIGN_OR_RETURN(l->area, in.Get<double>());
  if (!std::isfinite(l->area)) return Corrupt("area");
  CMAPS_ASSIGN_OR_RETURN(l->summary, GetSummary(in));
  return absl::OkStatus();
}

}  // namespace

std::string EncodeShapeSpectrum(const ShapeSpectrum& s) {
  ByteWriter out;
  out.PutArray(kMagic, 4);
  out.Put<uint32_t>(kSpectrumCodecVersion);
  const CotanLaplacian& l = s.laplacian;
  PutInts(out, l.component_vertices);
  PutInts(out, l.vertex_to_component);
  PutMatrix(out, l.faces);
  PutMatrix(out, l.vertices);
  PutSparse(out, l.stiffness);
  PutMatrix(out, Eigen::MatrixXd(l.mass));
  out.Put<double>(l.area);
  PutSummary(out, l.summary);
  PutMatrix(out, Eigen::MatrixXd(s.basis.eigenvalues));
  PutMatrix(out, s.basis.eigenvectors);
  out.Put<double>(s.basis.seconds);
  out.Put<int32_t>(s.basis.num_converged);
  PutMatrix(out, s.descriptors);
  PutMatrix(out, s.descriptor_coefficients);
  PutOperators(out, s.multiplication_ops);
  PutOperators(out, s.orientation_ops);
  PutInts(out, s.points);
  PutInts(out, s.sample_local);
  return out.Release();
}

absl::StatusOr<ShapeSpectrum> DecodeShapeSpectrum(std::string_view bytes,
                                                  const Shape& shape) {
  ByteReader in(bytes);
  std::vector<char> magic;
  CMAPS_RETURN_IF_ERROR(in.GetArray(4, &magic));
  if (std::string_view(magic.data(), 4) != std::string_view(kMagic, 4)) {
    return Corrupt("wrong magic");
  }
  CMAPS_ASSIGN_OR_RETURN(const uint32_t version, in.Get<uint32_t>());
  if (version != kSpectrumCodecVersion) return Corrupt("unknown version");
  ShapeSpectrum s;
  CMAPS_RETURN_IF_ERROR(DecodeLaplacian(in, shape, &s.laplacian));
  const int64_t nc = s.laplacian.num_vertices();
  CMAPS_ASSIGN_OR_RETURN(const Eigen::MatrixXd eigenvalues,
                         GetMatrix<Eigen::MatrixXd>(in));
  if (eigenvalues.cols() != 1 && eigenvalues.size() != 0) {
    return Corrupt("eigenvalues shape");
  }
  s.basis.eigenvalues = eigenvalues.reshaped();
  CMAPS_ASSIGN_OR_RETURN(s.basis.eigenvectors, GetMatrix<Eigen::MatrixXd>(in));
  if (s.basis.eigenvectors.rows() != nc ||
      s.basis.eigenvectors.cols() != s.basis.eigenvalues.size()) {
    return Corrupt("eigenvectors size");
  }
  CMAPS_ASSIGN_OR_RETURN(s.basis.seconds, in.Get<double>());
  CMAPS_ASSIGN_OR_RETURN(s.basis.num_converged, in.Get<int32_t>());
  CMAPS_ASSIGN_OR_RETURN(s.descriptors, GetMatrix<Eigen::MatrixXd>(in));
  if (s.descriptors.rows() != nc) return Corrupt("descriptor rows");
  CMAPS_ASSIGN_OR_RETURN(s.descriptor_coefficients, GetMatrix<Eigen::MatrixXd>(in));
  if (s.descriptor_coefficients.cols() != s.descriptors.cols() ||
      s.descriptor_coefficients.rows() > s.basis.eigenvectors.cols()) {
    return Corrupt("descriptor coefficients size");
  }
  const int64_t k = s.descriptor_coefficients.rows();
  CMAPS_ASSIGN_OR_RETURN(s.multiplication_ops, GetOperators(in, k));
  CMAPS_ASSIGN_OR_RETURN(s.orientation_ops, GetOperators(in, k));
  CMAPS_ASSIGN_OR_RETURN(s.points, GetInts(in, 0, nc));
  CMAPS_ASSIGN_OR_RETURN(s.sample_local, GetInts(in, -1, nc));
  if (static_cast<int>(s.sample_local.size()) != shape.num_samples()) {
    return Corrupt("one local id per sample is needed");
  }
  if (in.remaining() != 0) return Corrupt("trailing bytes");
  return s;
}

}  // namespace cmaps
