// Scene::TraceRadiance, the renderer's inner loop: the geometry of Scene::Intersect in single
// precision, four rays at a time with GCC/Clang vector extensions (SSE on x86-64, NEON on
// ARM), selects instead of branches; only the texture lookups (gathers) stay scalar. The
// arithmetic is plain IEEE single precision either way, so the images do not depend on the
// vector width.

#include <glog/logging.h>

#include <algorithm>
#include <cstring>
#include <vector>

#include "tools/simulate/scene.h"

namespace mimic::tools::simulate {

namespace {

typedef float V4f __attribute__((vector_size(16)));
typedef int V4i __attribute__((vector_size(16)));
constexpr int kLanes = 4;
// Rays per packet: enough to amortize the per-packet set-up, few enough to stay in L1.
constexpr int kVectors = 16;
constexpr int kPacket = kLanes * kVectors;
// Direction components of exactly +-0 are replaced by this, so 1/d stays finite with a sign
// that picks the right face (a ray parallel to a face plane never reaches it either way).
constexpr float kTinyComponent = 1e-30f;
// As Intersect's kMinHitT: a hit must lie ahead of the origin.
constexpr float kMinHitT = 1e-9f;

V4f Splat(float x) { return V4f{x, x, x, x}; }
V4i SplatInt(int x) { return V4i{x, x, x, x}; }
V4f Min(V4f a, V4f b) { return a < b ? a : b; }
V4f Max(V4f a, V4f b) { return a > b ? a : b; }
V4f NonZero(V4f d) { return d == Splat(0.0f) ? Splat(kTinyComponent) : d; }

// M * (x, y, z) for one lane group.
struct V4Vec {
  V4f x, y, z;
};
V4Vec Rotate(const Eigen::Matrix3f& M, V4f x, V4f y, V4f z) {
  return {NonZero(Splat(M(0, 0)) * x + Splat(M(0, 1)) * y + Splat(M(0, 2)) * z),
          NonZero(Splat(M(1, 0)) * x + Splat(M(1, 1)) * y + Splat(M(1, 2)) * z),
          NonZero(Splat(M(2, 0)) * x + Splat(M(2, 1)) * y + Splat(M(2, 2)) * z)};
}

// One box in the frame being traced: d_L = M d_I, the origin o_L in L.
struct FrameBox {
  Eigen::Matrix3f M;
  Eigen::Vector3f o_L;
  Eigen::Vector3f half;
  bool rotated = false;
  int first_surface = 0;
};

}  // namespace

void Scene::TraceRadiance(const Eigen::Matrix3d& R_WI, const Eigen::Vector3d& origin_W, const float* x_I,
                          const float* y_I, const float* z_I, int n, float* radiance, float* t_hit) const {
  CHECK(InsideRoom(origin_W)) << "the camera is outside the room at " << origin_W.transpose();
  const Eigen::Matrix3f R = R_WI.cast<float>();
  const Eigen::Vector3f o = origin_W.cast<float>();
  // The room's walls relative to the origin.
  const Eigen::Vector3f lo = (options_.room.min_W_m - origin_W).cast<float>();
  const Eigen::Vector3f hi = (options_.room.max_W_m - origin_W).cast<float>();
  std::vector<FrameBox> boxes;
  for (const Box& b : boxes_) {
    FrameBox f;
    f.rotated = b.rotated;
    f.M = (b.R_LW * R_WI).cast<float>();
    f.o_L = (b.R_LW * (origin_W - b.center_W)).cast<float>();
    f.half = b.half_m.cast<float>();
    f.first_surface = b.first_surface;
    boxes.push_back(f);
  }

  V4f xs[kVectors], ys[kVectors], zs[kVectors];  // the packet's rays in I
  V4f dx[kVectors], dy[kVectors], dz[kVectors];  // ... in W
  V4f t[kVectors];
  V4i face[kVectors];
  for (int start = 0; start < n; start += kPacket) {
    const int m = std::min(kPacket, n - start);
    // Copy in the packet, padding a short last one with its first ray.
    float* px = reinterpret_cast<float*>(xs);
    float* py = reinterpret_cast<float*>(ys);
    float* pz = reinterpret_cast<float*>(zs);
    std::memcpy(px, x_I + start, sizeof(float) * m);
    std::memcpy(py, y_I + start, sizeof(float) * m);
    std::memcpy(pz, z_I + start, sizeof(float) * m);
    for (int i = m; i < kPacket; ++i) {
      px[i] = px[0];
      py[i] = py[0];
      pz[i] = pz[0];
    }
    // World directions, and the room face each ray leaves through (the origin is inside).
    for (int j = 0; j < kVectors; ++j) {
      const V4Vec d = Rotate(R, xs[j], ys[j], zs[j]);
      dx[j] = d.x;
      dy[j] = d.y;
      dz[j] = d.z;
      const V4i x_pos = d.x > Splat(0.0f), y_pos = d.y > Splat(0.0f), z_pos = d.z > Splat(0.0f);
      const V4f tx = (x_pos ? Splat(hi.x()) : Splat(lo.x())) / d.x;
      const V4f ty = (y_pos ? Splat(hi.y()) : Splat(lo.y())) / d.y;
      const V4f tz = (z_pos ? Splat(hi.z()) : Splat(lo.z())) / d.z;
      // FaceIndex(axis, max side) = 2 axis + (max side).
      const V4i fx = x_pos ? SplatInt(1) : SplatInt(0);
      const V4i fy = y_pos ? SplatInt(3) : SplatInt(2);
      const V4i fz = z_pos ? SplatInt(5) : SplatInt(4);
      const V4i x_first = (tx <= ty) & (tx <= tz);
      const V4i y_first = ~x_first & (ty <= tz);
      t[j] = x_first ? tx : (y_first ? ty : tz);
      face[j] = x_first ? fx : (y_first ? fy : fz);
    }
    // Boxes by the slab method; the entry face is on the axis of the largest near distance,
    // on the min side when the ray travels toward +axis.
    for (const FrameBox& b : boxes) {
      const V4f ax0 = Splat(-b.half.x() - b.o_L.x()), ax1 = Splat(b.half.x() - b.o_L.x());
      const V4f ay0 = Splat(-b.half.y() - b.o_L.y()), ay1 = Splat(b.half.y() - b.o_L.y());
      const V4f az0 = Splat(-b.half.z() - b.o_L.z()), az1 = Splat(b.half.z() - b.o_L.z());
      const V4i first = SplatInt(b.first_surface);
      for (int j = 0; j < kVectors; ++j) {
        const V4Vec d = b.rotated ? Rotate(b.M, xs[j], ys[j], zs[j]) : V4Vec{dx[j], dy[j], dz[j]};
        const V4f ix = Splat(1.0f) / d.x, iy = Splat(1.0f) / d.y, iz = Splat(1.0f) / d.z;
        const V4f t1x = ax0 * ix, t2x = ax1 * ix;
        const V4f t1y = ay0 * iy, t2y = ay1 * iy;
        const V4f t1z = az0 * iz, t2z = az1 * iz;
        const V4f nx = Min(t1x, t2x), ny = Min(t1y, t2y), nz = Min(t1z, t2z);
        const V4f far = Min(Min(Max(t1x, t2x), Max(t1y, t2y)), Max(t1z, t2z));
        const V4i x_near = (nx >= ny) & (nx >= nz);
        const V4i y_near = ~x_near & (ny >= nz);
        const V4f near = x_near ? nx : (y_near ? ny : nz);
        const V4i zero = SplatInt(0);
        const V4i local_face =
            x_near ? (d.x < Splat(0.0f) ? SplatInt(1) : zero)
                   : (y_near ? (d.y < Splat(0.0f) ? SplatInt(3) : SplatInt(2)) : (d.z < Splat(0.0f) ? SplatInt(5) : SplatInt(4)));
        const V4i hit = (near <= far) & (near > Splat(kMinHitT)) & (near < t[j]);
        t[j] = hit ? near : t[j];
        face[j] = hit ? first + local_face : face[j];
      }
    }
    // Shading, per ray (texture lookups do not vectorize).
    const float* ts = reinterpret_cast<const float*>(t);
    const int* faces = reinterpret_cast<const int*>(face);
    const float* wx = reinterpret_cast<const float*>(dx);
    const float* wy = reinterpret_cast<const float*>(dy);
    const float* wz = reinterpret_cast<const float*>(dz);
    for (int i = 0; i < m; ++i) {
      const int s = faces[i];
      float albedo;
      if (s < kScreenSurface) {
        albedo = AlbedoLocal(s, o.x() + ts[i] * wx[i], o.y() + ts[i] * wy[i], o.z() + ts[i] * wz[i]);
      } else {
        const FrameBox& b = boxes[(s - kScreenSurface - 1) / kFacesPerBox];
        const Eigen::Vector3f d_L = b.rotated ? Eigen::Vector3f(b.M * Eigen::Vector3f(px[i], py[i], pz[i]))
                                              : Eigen::Vector3f(wx[i], wy[i], wz[i]);
        const Eigen::Vector3f p_L = b.o_L + ts[i] * d_L;
        albedo = AlbedoLocal(s, p_L.x(), p_L.y(), p_L.z());
      }
      radiance[start + i] = surfaces_[s].shade * albedo;
    }
    if (t_hit != nullptr) std::memcpy(t_hit + start, ts, sizeof(float) * m);
  }
}

}  // namespace mimic::tools::simulate
