#include "render/renderer.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>

#include "core/palette.h"
#include "core/texture.h"
#include "render/ray_scene.h"
#include "render/sky.h"

namespace charmix {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Counter-based random numbers: a value depends only on (seed, pixel, sample, dimension),
// which makes images independent of scheduling. Mixing from the "lowbias32" hash.
uint32_t mix(uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352dU;
  x ^= x >> 15;
  x *= 0x846ca68bU;
  x ^= x >> 16;
  return x;
}
uint32_t hash4(uint32_t a, uint32_t b, uint32_t c, uint32_t d) {
  return mix(a ^ mix(b ^ mix(c ^ mix(d + 0x9e3779b9U))));
}
double unitFloat(uint32_t h) { return (h >> 8) * (1.0 / 16777216.0); }

/// Stratified 2D samples: sample s of n sits in cell (s mod m, s div m) of an m x rows grid
/// (m * rows = n exactly, m the largest divisor of n up to sqrt(n), so every cell is used
/// and coverage stays unbiased), jittered inside it. Callers permute cells per dimension.
struct Strata {
  int m = 1, rows = 1;
  std::vector<std::array<double, 2>> corner;  // per cell: its lower corner in [0, 1)^2
  explicit Strata(int n) {
    for (int d = 1; d * d <= n; ++d)
      if (n % d == 0) m = d;
    rows = n / m;
    for (int c = 0; c < n; ++c) corner.push_back({double(c % m) / m, double(c / m) / rows});
  }
  void point(int cell, double jx, double jy, double& x, double& y) const {
    x = corner[cell][0] + jx / m;
    y = corner[cell][1] + jy / rows;
  }
};

void shuffle(std::vector<int>& order, uint32_t key) {
  for (size_t i = 0; i < order.size(); ++i) order[i] = int(i);
  for (size_t i = order.size(); i > 1; --i) {
    // Multiply-shift range reduction: uniform enough, and no division in the inner loop.
    size_t j = size_t((uint64_t(mix(key ^ (uint32_t(i) * 0x9e3779b9U))) * i) >> 32);
    std::swap(order[i - 1], order[j]);
  }
}

/// normalize() with one division instead of three: it runs several times per sample.
Vec3 unit(Vec3 a) {
  double l2 = dot(a, a);
  return l2 > 0 ? a * (1 / std::sqrt(l2)) : Vec3{};
}

/// Orthonormal basis around unit n (Duff et al. 2017, branchless).
void basis(Vec3 n, Vec3& t, Vec3& b) {
  double s = std::copysign(1.0, n.z);
  double a = -1.0 / (s + n.z), c = n.x * n.y * a;
  t = {1 + s * n.x * n.x * a, s * c, -s * n.x};
  b = {c, s + n.y * n.y * a, -n.y};
}

Vec3 cosineHemisphere(Vec3 n, double u, double v) {
  Vec3 t, b;
  basis(n, t, b);
  // Single-precision trig: plenty for a direction, and twice as fast as double libm.
  float phi = float(2 * kPi * v);
  double r = std::sqrt(u), cs = std::cos(phi), sn = std::sin(phi);
  return t * (r * cs) + b * (r * sn) + n * std::sqrt(1 - u);  // unit: orthonormal frame
}

Vec3 inCone(Vec3 axis, double cosMax, double u, double v) {
  Vec3 t, b;
  basis(axis, t, b);
  double c = 1 - u * (1 - cosMax), s = std::sqrt(std::max(0.0, 1 - c * c));
  float phi = float(2 * kPi * v);
  double cs = std::cos(phi), sn = std::sin(phi);
  return t * (s * cs) + b * (s * sn) + axis * c;  // unit: orthonormal frame
}

Vec3 mul(Vec3 a, Vec3 b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }

Ray makeRay(Vec3 o, Vec3 d, double tfar) {
  Ray r;
  r.org[0] = float(o.x), r.org[1] = float(o.y), r.org[2] = float(o.z);
  r.dir[0] = float(d.x), r.dir[1] = float(d.y), r.dir[2] = float(d.z);
  r.tnear = 0;
  r.tfar = float(tfar);
  return r;
}

// What one primary sample saw, kept until its shadow and sky rays come back.
struct SampleState {
  enum Kind { Miss, Character, Ground } kind = Miss;
  Vec3 albedo;
  Vec3 sunRadiance;  // unoccluded sun term (cosine included)
  Vec3 skyRadiance;  // unoccluded sky term for the sampled direction
};

class FrameRenderer {
 public:
  FrameRenderer(const RenderMesh& mesh, const Camera& camera, const Lighting& lighting,
                const RenderOptions& options)
      : mesh_(mesh), camera_(camera), light_(lighting), opt_(options), scene_(mesh),
        sky_(lighting), strata_(options.samplesPerPixel) {
    Bounds b = meshBounds(mesh);
    groundY_ = b.lo.y;
    // Self-intersection offset that scales with the character (centimetre or metre).
    epsilon_ = 1e-4 * std::max(b.radius(), 1e-6);
    for (int a = 0; a < 3; ++a) {
      boxLo_[a] = float(b.lo[a] - 10 * epsilon_);
      boxHi_[a] = float(b.hi[a] + 10 * epsilon_);
    }
    view_ = viewFrame(camera);
    tanY_ = std::tan(camera.fovY * kPi / 360);
    tanX_ = tanY_ * options.width / options.height;
    cosSun_ = std::cos(light_.sunAngle * 0.5 * kPi / 180);
    sunDir_ = unit(light_.sunDirection);
    // Light the underside by bounce off the ground: its irradiance-over-pi from an open sky.
    Vec3 skyAvg = (sky_.radiance({0, 1, 0}) + sky_.radiance(unit(Vec3{1, 0.2, 0}))) * 0.5;
    bounce_ = (light_.sunColor * (light_.sunIntensity * std::max(0.0, sunDir_.y)) + skyAvg) *
              light_.groundAlbedo;
    int maxLabel = 0;
    for (int l : mesh.labels) maxLabel = std::max(maxLabel, l);
    for (int i = 0; i <= maxLabel; ++i) {
      auto c = partColor(i);
      palette_.push_back(srgb8ToLinear(c));
    }
  }

  RenderedImage run() {
    RenderedImage img;
    img.width = opt_.width;
    img.height = opt_.height;
    size_t n = size_t(img.width) * img.height;
    img.rgba.assign(n * 4, 0.f);
    img.depth.assign(n, std::numeric_limits<float>::infinity());
    img.normal.assign(n * 3, 0.f);
    img.partId.assign(n, -1.f);
    img.shadow.assign(n, 0.f);
    img.albedo.assign(n * 3, 0.f);
    img.partCoverage.assign(n * 2 * kPartRanks, 0.f);
    for (size_t i = 0; i < img.partCoverage.size(); i += 2) img.partCoverage[i] = -1.f;
    const int ts = std::max(1, opt_.tileSize);
    const int tilesX = (img.width + ts - 1) / ts, tilesY = (img.height + ts - 1) / ts;
    std::atomic<uint64_t> rays{0}, traced{0};
    // Tiles keep a pixel's neighbours (and their rays' BVH nodes) on one thread.
    tbb::parallel_for(tbb::blocked_range<int>(0, tilesX * tilesY), [&](const auto& range) {
      Scratch s(opt_.samplesPerPixel);
      RayCount local;
      for (int tile = range.begin(); tile != range.end(); ++tile) {
        int x0 = (tile % tilesX) * ts, y0 = (tile / tilesX) * ts;
        for (int y = y0; y < std::min(y0 + ts, img.height); ++y)
          for (int x = x0; x < std::min(x0 + ts, img.width); ++x) {
            RayCount c = pixel(x, y, s, img);
            local.queries += c.queries;
            local.traced += c.traced;
          }
      }
      rays += local.queries;
      traced += local.traced;
    });
    img.rays = rays;
    img.tracedRays = traced;
    return img;
  }

 private:
  struct Scratch {
    std::vector<Ray> primary, secondary;
    std::vector<Hit> hits;
    std::unique_ptr<bool[]> blocked;
    std::vector<SampleState> state;
    std::vector<int> sunOrder, skyOrder;
    std::vector<int> slot;  // secondary ray 2i (sun) / 2i+1 (sky) -> stream index, or -1
    std::vector<Ray> streamRays;  // the primary rays sent to Embree ...
    std::vector<Hit> streamHits;  // ... their hits ...
    std::vector<int> primarySlot;  // ... and the sample each came from
    std::vector<int> labels;       // the part each labelled character sample hit
    std::vector<std::pair<int, int>> counts;  // (samples, part) per part seen
    explicit Scratch(int spp)
        : primary(spp), secondary(2 * spp), hits(spp), blocked(new bool[2 * spp]), state(spp),
          sunOrder(spp), skyOrder(spp), slot(2 * spp), streamRays(spp), streamHits(spp),
          primarySlot(spp) {
      labels.reserve(spp);
      counts.reserve(spp);
    }
  };

  Vec3 albedo(const std::array<int, 3>& tri, double u, double v, int label) const {
    if (opt_.material == Material::Albedo && !mesh_.colors.empty()) {
      const auto& a = mesh_.colors[tri[0]];
      const auto& b = mesh_.colors[tri[1]];
      const auto& c = mesh_.colors[tri[2]];
      const double w = 1 - u - v;
      return {a[0] * w + b[0] * u + c[0] * v, a[1] * w + b[1] * u + c[1] * v, a[2] * w + b[2] * u + c[2] * v};
    }
    if (opt_.material == Material::Parts) {
      if (label < 0) return Vec3{0.22, 0.22, 0.22};  // partColor(-1) grey, linear
      return palette_[label] * 0.8;
    }
    return {0.5, 0.45, 0.4};  // warm clay
  }

  struct RayCount {
    uint64_t queries = 0, traced = 0;
  };

  // Renders pixel (x, y) into img; returns the rays it asked about and those Embree traced.
  RayCount pixel(int x, int y, Scratch& s, RenderedImage& img) const {
    const int spp = opt_.samplesPerPixel;
    const uint32_t pix = uint32_t(y) * uint32_t(opt_.width) + uint32_t(x);
    // One full hash per pixel, then one mixing round per number.
    const uint32_t key = hash4(opt_.seed, pix, 0x9a11u, 0);
    auto rnd = [&](int sample, int dim) {
      return unitFloat(mix(key ^ (uint32_t(sample * 8 + dim) * 0x9e3779b9U)));
    };
    shuffle(s.sunOrder, hash4(opt_.seed, pix, 0xa11ceu, 1));
    shuffle(s.skyOrder, hash4(opt_.seed, pix, 0xb0b0u, 2));

    const Vec3 eye = camera_.position;
    for (int i = 0; i < spp; ++i) {
      double jx = opt_.jitter ? rnd(i, 0) : 0.5, jy = opt_.jitter ? rnd(i, 1) : 0.5, u, v;
      strata_.point(i, jx, jy, u, v);
      // rayDirection(camera_, ...) with the view frame hoisted out of the loop.
      double sx = (2 * (x + u) / opt_.width - 1) * tanX_, sy = (1 - 2 * (y + v) / opt_.height) * tanY_;
      Vec3 d = unit(view_.forward + view_.right * sx + view_.up * sy);
      s.primary[i] = makeRay(eye, d, std::numeric_limits<float>::infinity());
    }
    // Only rays that can reach the character's box go to Embree; the rest (most of a
    // framed shot's background) are misses without a traversal.
    int np = 0;
    for (int i = 0; i < spp; ++i) {
      s.hits[i] = Hit{};
      if (mayHitBounds(s.primary[i])) {
        s.primarySlot[np] = i;
        s.streamRays[np++] = s.primary[i];
      }
    }
    scene_.intersect(s.streamRays.data(), s.streamHits.data(), np, true);
    for (int k = 0; k < np; ++k) s.hits[s.primarySlot[k]] = s.streamHits[k];

    int nearest = -1, hitsCount = 0;
    s.labels.clear();
    for (int i = 0; i < spp; ++i) {
      const Ray& r = s.primary[i];
      Vec3 d{r.dir[0], r.dir[1], r.dir[2]};
      SampleState& st = s.state[i];
      Vec3 p, n;
      if (s.hits[i].prim >= 0) {
        const Hit& h = s.hits[i];
        ++hitsCount;
        if (nearest < 0 || h.t < s.hits[nearest].t) nearest = i;
        st.kind = SampleState::Character;
        p = eye + d * h.t;
        const auto& tri = mesh_.triangles[h.prim];
        Vec3 ng = geometricNormal(tri);
        n = shadingNormal(tri, h.u, h.v, ng);
        // Seen from behind (open meshes, inverted winding): shade the side we look at.
        if (dot(ng, d) > 0) ng = -ng, n = -n;
        p += ng * epsilon_;
        const int part = label(tri, h.u, h.v);
        st.albedo = albedo(tri, h.u, h.v, part);
        if (part >= 0) s.labels.push_back(part);
      } else if (light_.ground && d.y < 0 && eye.y > groundY_) {
        st.kind = SampleState::Ground;
        p = eye + d * ((groundY_ - eye.y) / d.y);
        n = {0, 1, 0};
        p += n * epsilon_;
      } else {
        st.kind = SampleState::Miss;
        continue;
      }
      double su, sv, ku, kv;
      strata_.point(s.sunOrder[i], rnd(i, 2), rnd(i, 3), su, sv);
      strata_.point(s.skyOrder[i], rnd(i, 4), rnd(i, 5), ku, kv);
      Vec3 ws = inCone(sunDir_, cosSun_, su, sv);
      Vec3 wk = cosineHemisphere(n, ku, kv);
      st.sunRadiance = light_.sunColor * (light_.sunIntensity * std::max(0.0, dot(n, ws)));
      if (light_.ground && ws.y <= 0) st.sunRadiance = {};  // the sun is below the ground
      st.skyRadiance = (light_.ground && wk.y < 0) ? bounce_ : sky_.radiance(wk);
      double skyFar = std::numeric_limits<float>::infinity();
      if (light_.ground && wk.y < 0) skyFar = (groundY_ - p.y) / wk.y;  // stop at the ground
      s.secondary[2 * i] = makeRay(p, ws, std::numeric_limits<float>::infinity());
      s.secondary[2 * i + 1] = makeRay(p, wk, std::max(0.0, skyFar));
    }
    // Pack the shadow and sky rays into one stream, leaving out those that cannot reach the
    // character's box: most of the frame is open ground, whose rays would all miss.
    int m = 0;
    for (int i = 0; i < spp; ++i) {
      s.slot[2 * i] = s.slot[2 * i + 1] = -1;
      if (s.state[i].kind == SampleState::Miss) continue;
      for (int k = 0; k < 2; ++k)
        if (mayHitBounds(s.secondary[2 * i + k])) {
          s.slot[2 * i + k] = m;
          s.secondary[m++] = s.secondary[2 * i + k];
        }
    }
    scene_.occluded(s.secondary.data(), s.blocked.get(), m);

    Vec3 colour, albedoSum;
    Vec3 groundLit, groundOpen;
    int groundCount = 0;
    auto blocked = [&](int ray) { return s.slot[ray] >= 0 && s.blocked[s.slot[ray]]; };
    for (int i = 0; i < spp; ++i) {
      const SampleState& st = s.state[i];
      if (st.kind == SampleState::Miss) continue;
      Vec3 sun = blocked(2 * i) ? Vec3{} : st.sunRadiance;
      Vec3 sky = blocked(2 * i + 1) ? Vec3{} : st.skyRadiance;
      if (st.kind == SampleState::Character) {
        colour += mul(st.albedo, sun + sky);
        albedoSum += st.albedo;
      } else {
        ++groundCount;
        groundLit += sun + sky;
        groundOpen += st.sunRadiance + st.skyRadiance;
      }
    }
    const size_t idx = size_t(y) * opt_.width + x;
    float* rgba = &img.rgba[idx * 4];
    rgba[0] = float(colour.x / spp);
    rgba[1] = float(colour.y / spp);
    rgba[2] = float(colour.z / spp);
    rgba[3] = float(double(hitsCount) / spp);
    for (int c = 0; c < 3; ++c) img.albedo[idx * 3 + c] = float(albedoSum[c] / spp);
    if (groundCount > 0) {
      double open = groundOpen.x + groundOpen.y + groundOpen.z;
      double lit = groundLit.x + groundLit.y + groundLit.z;
      double blocked = open > 0 ? std::clamp(1 - lit / open, 0.0, 1.0) : 0.0;
      img.shadow[idx] = float(blocked * groundCount / spp);
    }
    if (nearest >= 0) {
      const Hit& h = s.hits[nearest];
      const auto& tri = mesh_.triangles[h.prim];
      Vec3 n = shadingNormal(tri, h.u, h.v, geometricNormal(tri));
      // Camera-space depth: the unit ray's distance t projected on the viewing axis.
      const Ray& r = s.primary[nearest];
      img.depth[idx] = float(h.t * dot(Vec3{r.dir[0], r.dir[1], r.dir[2]}, view_.forward));
      img.normal[idx * 3 + 0] = float(n.x);
      img.normal[idx * 3 + 1] = float(n.y);
      img.normal[idx * 3 + 2] = float(n.z);
      img.partId[idx] = float(mesh_.labels.empty() ? -1 : label(tri, h.u, h.v));
    }
    rankParts(s, &img.partCoverage[idx * 2 * kPartRanks]);
        uint64_t queries = 0;
    for (int i = 0; i < spp; ++i) queries += s.state[i].kind != SampleState::Miss ? 2 : 0;
    return {uint64_t(spp) + queries, uint64_t(np) + uint64_t(m)};
  }

  // Cryptomatte's ranking filter with the box filter of the beauty: each part's share of
  // the pixel's samples, largest first (ties to the lower index, so frames are repeatable).
  void rankParts(Scratch& s, float* out) const {
    if (s.labels.empty()) return;
    std::sort(s.labels.begin(), s.labels.end());
    s.counts.clear();
    for (size_t i = 0; i < s.labels.size();) {
      size_t j = i;
      while (j < s.labels.size() && s.labels[j] == s.labels[i]) ++j;
      s.counts.push_back({-int(j - i), s.labels[i]});
      i = j;
    }
    std::sort(s.counts.begin(), s.counts.end());
    const int ranks = std::min<int>(kPartRanks, int(s.counts.size()));
    for (int k = 0; k < ranks; ++k) {
      out[2 * k] = float(s.counts[k].second);
      out[2 * k + 1] = float(double(-s.counts[k].first) / opt_.samplesPerPixel);
    }
  }

  // Slab test of a ray against the mesh's box (padded): false only when it surely misses.
  bool mayHitBounds(const Ray& r) const {
    float t0 = r.tnear, t1 = r.tfar;
    for (int a = 0; a < 3; ++a) {
      float inv = 1.f / r.dir[a];  // +-inf for axis-parallel rays, which the slabs handle
      float tn = (boxLo_[a] - r.org[a]) * inv, tf = (boxHi_[a] - r.org[a]) * inv;
      if (tn > tf) std::swap(tn, tf);
      t0 = std::max(t0, tn);
      t1 = std::min(t1, tf);
      if (!(t0 <= t1)) return false;
    }
    return true;
  }

  Vec3 vertex(int i) const {
    const auto& p = mesh_.positions[i];
    return {p[0], p[1], p[2]};
  }
  Vec3 geometricNormal(const std::array<int, 3>& t) const {
    return unit(cross(vertex(t[1]) - vertex(t[0]), vertex(t[2]) - vertex(t[0])));
  }
  // Interpolated vertex normal; falls back to the face normal where it degenerates.
  Vec3 shadingNormal(const std::array<int, 3>& t, double u, double v, Vec3 ng) const {
    auto at = [&](int i) {
      const auto& q = mesh_.normals[t[i]];
      return Vec3{q[0], q[1], q[2]};
    };
    Vec3 n = unit(at(0) * (1 - u - v) + at(1) * u + at(2) * v);
    return length(n) > 0 ? n : ng;
  }
  // The label of the vertex nearest the hit (largest barycentric weight).
  int label(const std::array<int, 3>& t, double u, double v) const {
    if (mesh_.labels.empty()) return -1;
    double w0 = 1 - u - v;
    int corner = (w0 >= u && w0 >= v) ? 0 : (u >= v ? 1 : 2);
    return mesh_.labels[t[corner]];
  }

  const RenderMesh& mesh_;
  Camera camera_;
  Lighting light_;
  RenderOptions opt_;
  RayScene scene_;
  Sky sky_;
  Strata strata_;
  ViewFrame view_;
  double tanX_ = 0, tanY_ = 0;
  double groundY_ = 0, epsilon_ = 0, cosSun_ = 1;
  float boxLo_[3] = {0, 0, 0}, boxHi_[3] = {0, 0, 0};
  Vec3 sunDir_, bounce_;
  std::vector<Vec3> palette_;
};

}  // namespace

const char* materialName(Material m) {
  switch (m) {
    case Material::Parts:
      return "parts";
    case Material::Albedo:
      return "albedo";
    case Material::Clay:
    default:
      return "clay";
  }
}

bool parseMaterial(const std::string& name, Material* m) {
  for (Material c : {Material::Clay, Material::Parts, Material::Albedo})
    if (name == materialName(c)) {
      *m = c;
      return true;
    }
  return false;
}

RenderedImage renderImage(const RenderMesh& mesh, const Camera& camera, const Lighting& lighting,
                          const RenderOptions& options) {
  // The arena bounds every thread this frame uses, Embree's BVH build included.
  tbb::task_arena arena(options.threads > 0 ? options.threads : tbb::task_arena::automatic);
  return arena.execute([&] {
    FrameRenderer r(mesh, camera, lighting, options);
    return r.run();
  });
}

}  // namespace charmix
