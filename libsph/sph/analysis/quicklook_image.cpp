#include "sph/analysis/quicklook_image.hpp"

#include <vtkImageData.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "sph/core/error.hpp"
#include "sph/io/atomic_file.hpp"
#include "sph/io/streams.hpp"

namespace sph::analysis {

namespace {
double percentile(std::vector<double> v, double q) {
  const auto k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}
}  // namespace

void write_quicklook_png(const Particles& p, const ImageOptions& o, const std::string& png_path,
                         const std::string& where) {
  const auto f = field_by_name(o.field);
  if (!f) throw InputError("--field", "unknown field '" + o.field + "'");
  if (!p.has(*f)) throw InputError(where, "has no /PartType0/" + std::string(info(*f).swift_name));
  if (p.empty()) throw InputError(where, "holds no particles");
  if (o.projection.size() != 2 || o.projection.find_first_not_of("xyz") != std::string::npos ||
      o.projection[0] == o.projection[1])
    throw InputError("--projection", "must be xy, xz or yz, got '" + o.projection + "'");
  const int a0 = o.projection[0] - 'x', a1 = o.projection[1] - 'x', a2 = 3 - a0 - a1;
  const std::size_t n = p.size();
  const auto x = p.vec(Field::position);
  const auto m = p.real(Field::mass);
  std::vector<double> value(n);
  if (info(*f).kind == FieldKind::vector3) {
    const auto v = p.vec(*f);
    for (std::size_t i = 0; i < n; ++i)
      value[i] = std::sqrt(v.x[i] * v.x[i] + v.y[i] * v.y[i] + v.z[i] * v.z[i]);
  } else if (info(*f).kind == FieldKind::symmetric_tensor) {
    // The tensor's Frobenius norm (symmetric: off-diagonal components twice).
    for (std::size_t i = 0; i < n; ++i) {
      double s2 = 0;
      for (int c = 0; c < 6; ++c) s2 += (c < 3 ? 1.0 : 2.0) * std::pow(p.component(*f, c)[i], 2);
      value[i] = std::sqrt(s2);
    }
  } else if (info(*f).kind == FieldKind::integer) {
    for (std::size_t i = 0; i < n; ++i) value[i] = static_cast<double>(p.integer(*f)[i]);
  } else {
    std::copy(p.real(*f).begin(), p.real(*f).end(), value.begin());
  }
  // Frame: the central 99% of the particles on each axis, plus 5% margins, square pixels.
  std::vector<double> u(x[a0].begin(), x[a0].end()), w(x[a1].begin(), x[a1].end());
  double u0 = percentile(u, 0.005), u1 = percentile(u, 0.995);
  double w0 = percentile(w, 0.005), w1 = percentile(w, 0.995);
  const double span = std::max({u1 - u0, w1 - w0, 1e-300});
  u0 -= 0.05 * span;
  u1 += 0.05 * span;
  w0 -= 0.05 * span;
  w1 += 0.05 * span;
  const int W = std::max(16, o.width);
  const double px = (u1 - u0) / W;
  const int H = std::max(16, static_cast<int>(std::ceil((w1 - w0) / px)));
  double zc = 0, M = 0;
  for (std::size_t i = 0; i < n; ++i) {
    zc += m[i] * x[a2][i];
    M += m[i];
  }
  zc /= M;
  const bool has_h = p.has(Field::smoothing_length);
  std::vector<double> mf(static_cast<std::size_t>(W) * static_cast<std::size_t>(H), 0.0),
      mw(mf.size(), 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double h = has_h ? p.real(Field::smoothing_length)[i] : 0.0;
    if (o.slice && std::abs(x[a2][i] - zc) >= std::max(h, px)) continue;
    const int ci = static_cast<int>(std::floor((x[a0][i] - u0) / px));
    const int cj = static_cast<int>(std::floor((x[a1][i] - w0) / px));
    const int rad = std::min(8, static_cast<int>(h / px));
    for (int dj = -rad; dj <= rad; ++dj)
      for (int di = -rad; di <= rad; ++di) {
        if (di * di + dj * dj > rad * rad) continue;
        const int I = ci + di, J = cj + dj;
        if (I < 0 || J < 0 || I >= W || J >= H) continue;
        const auto k =
            static_cast<std::size_t>(J) * static_cast<std::size_t>(W) + static_cast<std::size_t>(I);
        mf[k] += m[i] * value[i];
        mw[k] += m[i];
      }
  }
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  for (std::size_t k = 0; k < mf.size(); ++k)
    if (mw[k] > 0) {
      const double v = mf[k] / mw[k];
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  if (!(hi >= lo)) throw InputError(where, "no particle falls in the picture (slice empty?)");
  if (hi == lo) hi = lo + (lo == 0 ? 1 : std::abs(lo) * 1e-6);
  vtkNew<vtkLookupTable> lut;
  const bool logscale = lo > 0 && hi / lo > 100;
  if (logscale) lut->SetScaleToLog10();
  lut->SetTableRange(lo, hi);
  lut->SetHueRange(0.667, 0.0);  // blue (low) to red (high)
  lut->Build();
  vtkNew<vtkImageData> img;
  img->SetDimensions(W, H, 1);
  img->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  auto* rgb = static_cast<unsigned char*>(img->GetScalarPointer());
  for (std::size_t k = 0; k < mf.size(); ++k) {
    unsigned char c[3] = {0, 0, 0};  // empty pixels black
    if (mw[k] > 0) {
      const unsigned char* q = lut->MapValue(mf[k] / mw[k]);
      c[0] = q[0];
      c[1] = q[1];
      c[2] = q[2];
    }
    std::copy(c, c + 3, rgb + 3 * k);  // VTK images start at the bottom row, as w does
  }
  vtkNew<vtkPNGWriter> writer;
  writer->SetInputData(img);
  if (io::is_stream(png_path)) {  // "-": the PNG's bytes on standard output (issue 25, item 10)
    writer->WriteToMemoryOn();
    writer->Write();
    vtkUnsignedCharArray* bytes = writer->GetResult();
    if (writer->GetErrorCode() != 0 || bytes == nullptr)
      throw InputError(png_path, "VTK could not write the PNG");
    const auto* data = bytes->GetPointer(0);
    io::write_standard_output(std::string(
        reinterpret_cast<const char*>(data),
        static_cast<std::size_t>(bytes->GetNumberOfTuples() * bytes->GetNumberOfComponents())));
    return;
  }
  io::AtomicOutput out(png_path);
  writer->SetFileName(out.temporary_path().c_str());
  writer->Write();
  if (writer->GetErrorCode() != 0) throw InputError(png_path, "VTK could not write the PNG");
  out.commit();
}

}  // namespace sph::analysis
