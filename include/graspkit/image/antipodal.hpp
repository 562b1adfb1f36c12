#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <type_traits>
#include <vector>

#include "graspkit/core/error.hpp"
#include "graspkit/core/types.hpp"
#include "graspkit/image/camera.hpp"
#include "graspkit/image/detail/image_common.hpp"
#include "graspkit/image/normals.hpp"
#include "graspkit/image/rotation.hpp"

/// @file
/// Antipodal refinement of parallel-jaw grasp candidates on a depth image: march each jaw along
/// the grasp axis from outside inward to the object's silhouette, back-project the two contacts,
/// check the width against the gripper and the friction cones against the 2-D depth-gradient
/// normals (Nguyen 1988's two-contact test), then turn the axis toward the contact normals until
/// it is a fixed point. See docs/antipodal.md for the formulas and the choices.
///
/// Conventions: H × W row-major depth (metres; 0, NaN, negative or infinite = missing), pixel
/// (u, v) = (column, row), pixel centres at integer coordinates, grasp angle θ from +u toward +v
/// (a grasp at θ is the grasp at θ + π; results report θ ∈ [0, π)). Camera frame x right, y down,
/// z forward (metres). Contact normals point INTO the object.
///
/// The march. Let c be the candidate centre, d = (cos θ, sin θ) and L the pixel length of half the
/// gripper's maximum opening at the centre's depth z_c: L = (o/2) |(fx cos θ, fy sin θ)| / z_c.
/// Jaw 0 starts at c − L d and moves along +d, jaw 1 starts at c + L d and moves along −d; both
/// sample the depth at the nearest pixel every `step` pixels until the centre. A sample is
///  - outside when its nearest pixel is outside the image (never a contact; the jaw starts at
///    the image border when c ± L d is outside),
///  - missing when the depth is missing (a hole is never a contact),
///  - object when z < z_bg − contact_threshold (z_bg = the background/table depth),
///  - background otherwise.
/// The first object sample ends the march; bisection on the same classification between it and
/// the previous (non-object) sample finds the first object pixel, and the contact is the point
/// where the axis enters that pixel's square (a pixel boundary: within ±0.5 px of a step edge).
/// The contact's depth and 2-D normal (depth_gradient_normals()) are those of its object pixel.

namespace graspkit {

/// Outcome of one grasp candidate. Checked in the listed order, except that kTooWide by 3-D
/// contact distance is decided after the contacts are found (after kNoContact).
enum class GraspStatus {
  kAccepted,             ///< both contacts found, width ≤ max opening, both inside the cones
  kOutsideImage,         ///< the centre's nearest pixel is outside the image
  kOnMissingDepth,       ///< the centre pixel's depth is missing
  kCentreOffObject,      ///< the centre pixel is background (require_centre_on_object)
  kTooWide,              ///< a jaw starts on the object (it does not fit the opening) or the
                         ///< 3-D contact distance exceeds the maximum opening
  kNoContact,            ///< a jaw reaches the centre without meeting the object, or the object
                         ///< extends past the image border where the jaw would start
  kOutsideFrictionCone,  ///< a contact normal is outside its friction cone (or undefined)
};

/// Name of a GraspStatus ("kAccepted", ...).
[[nodiscard]] inline const char* to_string(GraspStatus s) noexcept {
  switch (s) {
    case GraspStatus::kAccepted:
      return "kAccepted";
    case GraspStatus::kOutsideImage:
      return "kOutsideImage";
    case GraspStatus::kOnMissingDepth:
      return "kOnMissingDepth";
    case GraspStatus::kCentreOffObject:
      return "kCentreOffObject";
    case GraspStatus::kTooWide:
      return "kTooWide";
    case GraspStatus::kNoContact:
      return "kNoContact";
    case GraspStatus::kOutsideFrictionCone:
      return "kOutsideFrictionCone";
  }
  return "unknown";
}

/// Parallel-jaw gripper.
template <typename Scalar = double>
struct GripperModel {
  Scalar max_opening = Scalar(0.085);  ///< maximum jaw opening, metres (> 0; RG2 / MetaGrasp)
  /// Finger (jaw) width across the axis, metres (> 0). Used as the soft-finger contact patch
  /// diameter of the analytic affordance's Ferrari–Canny ε (finger radius = width / 2).
  Scalar finger_width = Scalar(0.02);
};

/// A grasp candidate: pixel centre (u, v), angle θ (radians, |θ| ≤ 2π) and a score (any finite
/// value; larger is better).
template <typename Scalar = double>
struct GraspCandidate {
  Scalar u = 0;
  Scalar v = 0;
  Scalar theta = 0;
  Scalar score = 0;
};

/// Options of the antipodal test and of the refinement.
template <typename Scalar = double>
struct AntipodalOptions {
  Scalar friction = Scalar(0.5);  ///< Coulomb μ ≥ 0; cone test cos ≥ 1/sqrt(1 + μ²)
  /// Background (table) depth z_bg in metres; std::nullopt = background_depth(depth) (the mode
  /// of the valid depths, computed once per call, O(W·H)).
  std::optional<Scalar> background_depth;
  Scalar contact_threshold = Scalar(0.005);  ///< object iff z < z_bg − threshold (metres, > 0)
  Scalar step = Scalar(1);                   ///< march step in pixels (0 < step ≤ 8)
  int bisection_steps = 6;                   ///< bisections of the crossing (0..30)
  int max_iterations = 8;                    ///< refinement iterations (≥ 0; 0 = no refinement)
  /// Fixed point: the proposed update has |Δθ| mod π ≤ angle_tolerance (radians, ≥ 0; default
  /// 2°, the scatter of silhouette normals along a staircase edge) ...
  Scalar angle_tolerance = Scalar(detail::kPi / 90);
  /// ... and |Δc| ≤ centre_tolerance (pixels, ≥ 0).
  Scalar centre_tolerance = Scalar(0.5);
  bool recentre = true;                  ///< refinement moves the centre to the contacts' midpoint
  bool require_centre_on_object = true;  ///< the centre pixel must be an object pixel
  /// 2-D contact normals: min_gradient, smoothing_radius and window as in
  /// depth_gradient_normals() (the
  /// contact normal equals that map's normal at the contact pixel); relative_jump_threshold is
  /// validated but unused here.
  NormalOptions<Scalar> normals;
};

/// Result of evaluating (and refining) one candidate.
///
/// The geometric fields describe the grasp at `centre`/`theta`. Contacts, normals, widths and the
/// 3-D frame are meaningful when `contacts_found` (statuses kAccepted, kOutsideFrictionCone and
/// kTooWide by 3-D width); otherwise the 3-D fields describe the uncontacted axis: centre_3d is
/// the back-projected centre (at the background depth when its depth is missing), axis_3d the
/// axis direction, width_px / width_m the full opening, closing_depth = centre_3d.z().
template <typename Scalar = double>
struct AntipodalGrasp {
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  GraspStatus status = GraspStatus::kNoContact;
  Vector2 centre = Vector2::Zero();  ///< pixel centre (u, v): contacts' midpoint when refined
  Scalar theta = 0;                  ///< grasp angle in [0, π)
  Scalar score = 0;                  ///< the candidate's score
  bool contacts_found = false;       ///< both contacts located
  /// Contact pixels (subpixel): [0] on the −d side (jaw closing along +d), [1] on the +d side.
  std::array<Vector2, 2> contacts_px{Vector2::Zero(), Vector2::Zero()};
  /// The object pixels (u, v) the contacts enter: their depth and 2-D normal are used.
  std::array<Eigen::Vector2i, 2> contact_pixels{Eigen::Vector2i::Zero(), Eigen::Vector2i::Zero()};
  /// Back-projected contacts (camera frame, metres) at their pixels' depths.
  std::array<Vector3<Scalar>, 2> contacts{Vector3<Scalar>::Zero(), Vector3<Scalar>::Zero()};
  /// Inward 2-D normals (unit, pixel plane) at the contacts; zero where undefined.
  std::array<Vector2, 2> normals_px{Vector2::Zero(), Vector2::Zero()};
  /// Inward normals lifted to the camera's x-y plane (unit, metric): (n_u fx, n_v fy, 0)/|·|.
  std::array<Vector3<Scalar>, 2> normals{Vector3<Scalar>::Zero(), Vector3<Scalar>::Zero()};
  std::array<bool, 2> normals_valid{false, false};
  /// cos of the angle between each inward normal and its jaw's closing direction (metric x-y
  /// plane); 0 where the normal is undefined. Accepted iff both ≥ 1/sqrt(1 + μ²).
  std::array<Scalar, 2> cone_cosines{Scalar(0), Scalar(0)};
  Scalar width_px = 0;                                  ///< pixel distance of the contacts
  Scalar width_m = 0;                                   ///< 3-D distance of the contacts (metres)
  Vector3<Scalar> centre_3d = Vector3<Scalar>::Zero();  ///< contacts' midpoint, camera frame
  Vector3<Scalar> axis_3d = Vector3<Scalar>::UnitX();   ///< unit closing axis, contact 0 → 1
  Scalar closing_depth = 0;  ///< z of centre_3d: the depth where the jaws close (metres)
  int iterations = 0;        ///< refinement updates applied
  bool converged = false;    ///< the refinement reached its fixed point (then it is idempotent)
};

/// How the result's best grasp was chosen.
enum class GraspSelection {
  kAccepted,      ///< the highest-scoring accepted (refined) grasp
  kFallback,      ///< none accepted: the highest-scoring candidate at its original axis
  kNoCandidates,  ///< the candidate list was empty (best is default-constructed)
};

/// Result of refine_grasps().
template <typename Scalar = double>
struct AntipodalResult {
  GraspSelection selection = GraspSelection::kNoCandidates;
  std::size_t best_index = 0;   ///< index of `best` in the candidate list (not kNoCandidates)
  AntipodalGrasp<Scalar> best;  ///< the selected grasp
  std::vector<AntipodalGrasp<Scalar>> grasps;  ///< per candidate, refined, in input order
};

namespace detail {

template <typename Scalar>
void check_gripper(const GripperModel<Scalar>& g, const char* fn) {
  const double o = static_cast<double>(g.max_opening), f = static_cast<double>(g.finger_width);
  require(std::isfinite(o) && o > 0, fn, "gripper max_opening must be finite and > 0, got ", o);
  require(std::isfinite(f) && f > 0, fn, "gripper finger_width must be finite and > 0, got ", f);
}

template <typename Scalar>
void check_antipodal_options(const AntipodalOptions<Scalar>& o, const char* fn) {
  const double mu = static_cast<double>(o.friction);
  require(std::isfinite(mu) && mu >= 0, fn, "friction mu must be finite and >= 0, got ", mu);
  if (o.background_depth) {
    const double b = static_cast<double>(*o.background_depth);
    require(std::isfinite(b) && b > 0, fn, "background_depth must be finite and > 0, got ", b);
  }
  const double t = static_cast<double>(o.contact_threshold);
  require(std::isfinite(t) && t > 0, fn, "contact_threshold must be finite and > 0, got ", t);
  const double s = static_cast<double>(o.step);
  require(std::isfinite(s) && s > 0 && s <= 8, fn, "step must be in (0, 8] pixels, got ", s);
  require(o.bisection_steps >= 0 && o.bisection_steps <= 30, fn,
          "bisection_steps must be in 0..30, got ", o.bisection_steps);
  require(o.max_iterations >= 0, fn, "max_iterations must be >= 0, got ", o.max_iterations);
  const double at = static_cast<double>(o.angle_tolerance);
  require(std::isfinite(at) && at >= 0, fn, "angle_tolerance must be finite and >= 0, got ", at);
  const double ct = static_cast<double>(o.centre_tolerance);
  require(std::isfinite(ct) && ct >= 0, fn, "centre_tolerance must be finite and >= 0, got ", ct);
  check_normal_options(o.normals, fn);
}

template <typename Scalar>
void check_candidate(const GraspCandidate<Scalar>& c, std::size_t i, const char* fn) {
  const double u = static_cast<double>(c.u), v = static_cast<double>(c.v);
  const double t = static_cast<double>(c.theta), s = static_cast<double>(c.score);
  require(std::isfinite(u), fn, "candidate ", i, " has a non-finite u = ", u);
  require(std::isfinite(v), fn, "candidate ", i, " has a non-finite v = ", v);
  require(std::isfinite(t) && std::abs(t) <= 2 * kPi, fn, "candidate ", i,
          " angle theta must be finite with |theta| <= 2 pi (radians), got ", t);
  require(std::isfinite(s), fn, "candidate ", i, " has a non-finite score = ", s);
}

template <typename Scalar>
void check_image_and_intrinsics(const CameraIntrinsics<Scalar>& intrinsics,
                                const DepthRef<Scalar>& depth, const char* fn) {
  validate_intrinsics(intrinsics, fn);
  check_depth_image(depth, fn);
  require(depth.rows() == intrinsics.height && depth.cols() == intrinsics.width, fn,
          "depth image is ", depth.rows(), " x ", depth.cols(), " (rows x cols), expected ",
          intrinsics.height, " x ", intrinsics.width, " from the intrinsics");
}

/// θ mod π in [0, π).
template <typename Scalar>
[[nodiscard]] inline Scalar wrap_pi(Scalar theta) noexcept {
  const Scalar pi = static_cast<Scalar>(kPi);
  Scalar t = std::fmod(theta, pi);
  if (t < 0) t += pi;
  if (t >= pi) t -= pi;
  return t;
}

/// Lazily filled cache of 2-D contact normals per pixel (open addressing, linear probing): a
/// batch of candidates on the same silhouettes and the refinement's re-marches meet the same
/// contact pixels many times. Small and heap-reused (no H × W buffer: on a fresh allocation its
/// page faults would cost more than the normals). Values are gradient_normal_at()'s, so results
/// are bit-identical with and without the cache.
template <typename Scalar>
class NormalCache {
 public:
  /// Starts small (16 KB for float) and doubles at 70 % load: stays below the allocator's
  /// mmap threshold for typical batches, so repeated calls reuse heap memory without page faults.
  /// @param capacity initial number of slots (a power of two).
  explicit NormalCache(std::size_t capacity = 1024) : slots_(capacity) {}

  /// The normal of pixel (iu, iv) (computed on the first request).
  [[nodiscard]] bool get(const DepthRef<Scalar>& depth, Eigen::Index iu, Eigen::Index iv,
                         int radius, Scalar min_gradient, Scalar& nu, Scalar& nv,
                         NormalWindow window = NormalWindow::kCoherent) {
    const Eigen::Index index = iv * depth.cols() + iu;
    if (index >= Eigen::Index(0xFFFFFFFF))  // keys are 32-bit: compute directly
      return gradient_normal_at(depth, iu, iv, radius, min_gradient, nu, nv, window);
    const std::uint32_t key = static_cast<std::uint32_t>(index) + 1;  // 0 = empty slot
    const std::size_t mask = slots_.size() - 1;
    std::size_t i = slot_of(key, mask);
    for (; slots_[i].key != 0; i = (i + 1) & mask) {
      if (slots_[i].key == key) {
        nu = slots_[i].nu;
        nv = slots_[i].nv;
        return slots_[i].valid != 0;
      }
    }
    const bool ok = gradient_normal_at(depth, iu, iv, radius, min_gradient, nu, nv, window);
    slots_[i] = Slot{key, static_cast<std::uint8_t>(ok ? 1 : 0), nu, nv};
    if (10 * ++size_ > 7 * slots_.size()) grow();
    return ok;
  }

 private:
  struct Slot {
    std::uint32_t key = 0;  ///< pixel index + 1; 0 = empty
    std::uint8_t valid = 0;
    Scalar nu = 0, nv = 0;
  };

  [[nodiscard]] static std::size_t slot_of(std::uint32_t key, std::size_t mask) noexcept {
    return static_cast<std::size_t>((std::uint64_t(key) * 0x9E3779B97F4A7C15ull) >> 32) & mask;
  }

  void grow() {
    std::vector<Slot> old(slots_.size() * 2);
    old.swap(slots_);
    const std::size_t mask = slots_.size() - 1;
    for (const Slot& s : old) {
      if (s.key == 0) continue;
      std::size_t i = slot_of(s.key, mask);
      while (slots_[i].key != 0) i = (i + 1) & mask;
      slots_[i] = s;
    }
  }

  std::vector<Slot> slots_;
  std::size_t size_ = 0;
};

/// Everything the march needs, validated once per call.
template <typename Scalar>
struct AntipodalContext {
  const CameraIntrinsics<Scalar>* k;
  const DepthRef<Scalar>* depth;
  Scalar object_below;  ///< z_bg − threshold: object iff z < this
  Scalar background;
  Scalar half_opening;
  Scalar max_opening;
  Scalar cos_mu;
  const AntipodalOptions<Scalar>* options;
  const Scalar* data;   ///< depth.data()
  Eigen::Index stride;  ///< depth.outerStride()
  Scalar cols, rows;    ///< image size as Scalar
  /// Every pixel index iv·stride + iu is < 2^24 (exact in float: the SIMD march).
  bool float_index = false;
  bool avx2 = false;  ///< the CPU has AVX2 (the float march dispatches to it)
  /// Optional per-call cache of contact normals (nullptr: computed at every contact).
  NormalCache<Scalar>* normal_cache = nullptr;
};

enum class SampleClass : std::uint8_t { kOutside, kMissing, kBackground, kObject };

template <typename Scalar>
struct Sample {
  SampleClass cls;
  Eigen::Index iu, iv;
};

template <typename Scalar>
[[nodiscard]] inline Sample<Scalar> classify(const AntipodalContext<Scalar>& cx, Scalar pu,
                                             Scalar pv) noexcept {
  const Scalar su = pu + Scalar(0.5), sv = pv + Scalar(0.5);
  // Inside iff 0 <= floor(p + ½) < size; for su >= 0 the truncating cast is the floor.
  if (!(su >= 0 && sv >= 0 && su < cx.cols && sv < cx.rows)) return {SampleClass::kOutside, 0, 0};
  const Eigen::Index iu = static_cast<Eigen::Index>(su), iv = static_cast<Eigen::Index>(sv);
  const Scalar z = cx.data[iv * cx.stride + iu];
  if (!(z > 0 && z <= std::numeric_limits<Scalar>::max())) return {SampleClass::kMissing, iu, iv};
  return {z < cx.object_below ? SampleClass::kObject : SampleClass::kBackground, iu, iv};
}

/// Object test of a pixel inside the image: the classify() kObject test without bounds test.
template <typename Scalar>
[[nodiscard]] inline bool object_inside(const AntipodalContext<Scalar>& cx, Eigen::Index iu,
                                        Eigen::Index iv) noexcept {
  const Scalar z = cx.data[iv * cx.stride + iu];
  return (z < cx.object_below) & (z > 0);  // NaN, <= 0 and +inf are not object (ob is finite)
}

enum class JawOutcome { kContact, kStartsOnObject, kClippedOnObject, kNone };

template <typename Scalar>
struct JawResult {
  JawOutcome outcome = JawOutcome::kNone;
  /// kContact: after march_jaw() the first object sample's distance from the centre (pixels),
  /// after bisect_contacts() the contact's.
  Scalar t = 0;
  Scalar t_prev = 0;            ///< the previous (non-object) sample (march_jaw())
  bool inside = false;          ///< the whole path is inside the image (march_jaw())
  Eigen::Index iu = 0, iv = 0;  ///< the object pixel
};

#if defined(__SSE2__)
/// The inside-image march of march_jaw() for float, S::kLanes samples per block (S: the SIMD
/// traits of normals.hpp, Sse2Float or Avx2Float). The t sequence is the scalar one: with an
/// integer step and length < 2^22 every t = length − k·step is exact, so the block is
/// max(length − k·step, 0) (vector, no serial chain), otherwise the serial recurrence
/// t ← max(t − step, 0) (once t = 0 it stays 0: lanes after the last sample repeat it, so the
/// first hit is always a real sample). The positions are the same expressions (cu + t·su) + ½
/// rounded by truncation, the pixel index iv·stride + iu is evaluated exactly in float
/// (cx.float_index: every index < 2^24), then one load per lane (a gather) and one vector object
/// test (0 < z < z_bg − threshold; NaN fails). The first object sample of the block in t order
/// is the scalar loop's first object sample, so the contact (bisection) is identical. Written
/// once as a macro for the reason given above GRASPKIT_DETAIL_FINISH_ROW_LANES in normals.hpp.
#define GRASPKIT_DETAIL_MARCH_INSIDE_LANES(ATTRIBUTES, NAME)                                     \
  template <typename S, typename Contact>                                                        \
  [[nodiscard]] ATTRIBUTES JawResult<float> NAME(const AntipodalContext<float>& cx, float cu,    \
                                                 float cv, float su, float sv, float length,     \
                                                 Contact&& contact) {                            \
    using Real = typename S::Real;                                                               \
    using Int = typename S::Int;                                                                 \
    constexpr int kLanes = S::kLanes;                                                            \
    const float step = cx.options->step;                                                         \
    const Real vcu = S::set1(cu), vcv = S::set1(cv);                                             \
    const Real vsu = S::set1(su), vsv = S::set1(sv), half = S::set1(0.5f);                       \
    const Real stride = S::set1(static_cast<float>(cx.stride));                                  \
    const Real ob = S::set1(cx.object_below), zero = S::zero();                                  \
    auto next = [step](float x) { return x - step < 0 ? 0.0f : x - step; };                      \
    const bool integer_step = step == std::floor(step) && length < 4194304.0f;                   \
    const Real vlength = S::set1(length), vstep = S::set1(kLanes * step);                        \
    Real vks = S::mul(S::iota(), S::set1(step)); /* lane k: k * step */                          \
    float t = length, t_prev = length;                                                           \
    for (;;) {                                                                                   \
      Real vt;                                                                                   \
      float t_last; /* the block's last t: scalar on the serial chain */                         \
      if (integer_step) {                                                                        \
        vt = S::max(S::sub(vlength, vks), zero);                                                 \
        vks = S::add(vks, vstep);                                                                \
        t_last = S::last(vt);                                                                    \
      } else {                                                                                   \
        float lanes[kLanes];                                                                     \
        lanes[0] = t;                                                                            \
        for (int k = 1; k < kLanes; ++k)                                                         \
          lanes[k] = lanes[k - 1] == 0 ? lanes[k - 1] : next(lanes[k - 1]);                      \
        vt = S::set_lanes(lanes);                                                                \
        t_last = lanes[kLanes - 1];                                                              \
      }                                                                                          \
      const Real pu = S::add(S::add(vcu, S::mul(vt, vsu)), half);                                \
      const Real pv = S::add(S::add(vcv, S::mul(vt, vsv)), half);                                \
      const Int iu = S::truncate(pu), iv = S::truncate(pv);                                      \
      const Real fi = S::add(S::mul(S::to_real(iv), stride), S::to_real(iu)); /* exact < 2^24 */ \
      const Real z = S::gather(cx.data, S::truncate(fi));                                        \
      const int hit = S::movemask(S::bit_and(S::lt(z, ob), S::lt(zero, z)));                     \
      if (hit != 0) {                                                                            \
        alignas(32) float ts[kLanes];                                                            \
        S::store(ts, vt);                                                                        \
        const int k = __builtin_ctz(static_cast<unsigned>(hit));                                 \
        if (k == 0 && ts[0] == length) {                                                         \
          JawResult<float> r;                                                                    \
          r.outcome = JawOutcome::kStartsOnObject;                                               \
          return r;                                                                              \
        }                                                                                        \
        alignas(32) std::int32_t us[kLanes], vs[kLanes];                                         \
        S::store(us, iu);                                                                        \
        S::store(vs, iv);                                                                        \
        return contact(ts[k], k > 0 ? ts[k - 1] : t_prev, Eigen::Index(us[k]),                   \
                       Eigen::Index(vs[k]), true);                                               \
      }                                                                                          \
      if (t_last == 0) return JawResult<float>{};                                                \
      t_prev = t_last;                                                                           \
      t = next(t_last);                                                                          \
    }                                                                                            \
  }

GRASPKIT_DETAIL_MARCH_INSIDE_LANES(, march_inside_lanes)
#if defined(GRASPKIT_NORMALS_AVX2_DISPATCH)
GRASPKIT_DETAIL_MARCH_INSIDE_LANES(GRASPKIT_DETAIL_TARGET_AVX2, march_inside_lanes_avx2)
#endif
#undef GRASPKIT_DETAIL_MARCH_INSIDE_LANES
#endif

/// Jaw with side s = ∓1 starting at c + s L d, moving toward c: its first object sample
/// (outcome kContact, located by bisect_contacts()) or why there is none.
template <typename Scalar>
[[nodiscard]] JawResult<Scalar> march_jaw(const AntipodalContext<Scalar>& cx, Scalar cu, Scalar cv,
                                          Scalar du, Scalar dv, Scalar side, Scalar length) {
  const Scalar step = cx.options->step;
  JawResult<Scalar> r;
  const Scalar su = side * du, sv = side * dv;
  // First object sample at t (object pixel (iu, iv)), previous (non-object) sample at t_prev;
  // bisect_contacts() then locates the contact between them.
  auto contact = [&](Scalar t, Scalar t_prev, Eigen::Index iu, Eigen::Index iv, bool inside) {
    r.outcome = JawOutcome::kContact;
    r.t = t;
    r.t_prev = t_prev;
    r.inside = inside;
    r.iu = iu;
    r.iv = iv;
    return r;
  };
  Scalar t_prev = length;
  // Fast path: when both ends of the jaw's path are at least ½ px inside the image, every sample
  // is inside (positions along the segment; rounding ≪ ½ px), so the march needs neither the
  // bounds test nor the missing/background distinction. Same t sequence and position
  // expressions as classify(): the same samples, the same first object sample and bisection.
  const Scalar eu = cu + length * su, ev = cv + length * sv;
  if (std::min(cu, eu) >= 0 && std::max(cu, eu) <= cx.cols - 1 && std::min(cv, ev) >= 0 &&
      std::max(cv, ev) <= cx.rows - 1) {
#if defined(__SSE2__)
    if constexpr (std::is_same_v<Scalar, float>) {
      if (cx.float_index) {
#if defined(GRASPKIT_NORMALS_AVX2_DISPATCH)
        if (cx.avx2 && step == std::floor(step) && length < 4194304.0f)
          return march_inside_lanes_avx2<Avx2Float>(cx, cu, cv, su, sv, length, contact);
#endif
        return march_inside_lanes<Sse2Float>(cx, cu, cv, su, sv, length, contact);
      }
    }
#endif
    for (Scalar t = length;; t -= step) {
      if (t < 0) t = 0;
      const Eigen::Index iu = static_cast<Eigen::Index>(cu + t * su + Scalar(0.5));
      const Eigen::Index iv = static_cast<Eigen::Index>(cv + t * sv + Scalar(0.5));
      if (object_inside(cx, iu, iv)) {
        if (t == length) {
          r.outcome = JawOutcome::kStartsOnObject;
          return r;
        }
        return contact(t, t_prev, iu, iv, true);
      }
      t_prev = t;
      if (t == 0) return r;
    }
  }
  bool seen_inside = false;
  for (Scalar t = length;; t -= step) {
    if (t < 0) t = 0;
    const Sample<Scalar> s = classify(cx, cu + t * su, cv + t * sv);
    if (s.cls == SampleClass::kObject) {
      if (!seen_inside) {
        r.outcome = t == length ? JawOutcome::kStartsOnObject : JawOutcome::kClippedOnObject;
        return r;
      }
      return contact(t, t_prev, s.iu, s.iv, false);
    }
    if (s.cls != SampleClass::kOutside) seen_inside = true;
    t_prev = t;
    if (t == 0) break;
  }
  return r;
}

/// The contact of a jaw (side s, direction (su, sv) = s d) from its bisection bracket: where the
/// axis enters the object pixel's square [iu ± ½] × [iv ± ½] (coming from larger t), clamped to
/// [lo, hi]: independent of where the samples fell, so recentring along the same axis reproduces
/// the same contacts.
template <typename Scalar>
void finish_contact(Scalar cu, Scalar cv, Scalar su, Scalar sv, Scalar lo, Scalar hi,
                    Eigen::Index iu, Eigen::Index iv, JawResult<Scalar>& r) noexcept {
  Scalar t_enter = hi;
  const Scalar pu = static_cast<Scalar>(iu), pv = static_cast<Scalar>(iv);
  if (su != 0) {
    const Scalar ta = (pu - Scalar(0.5) - cu) / su, tb = (pu + Scalar(0.5) - cu) / su;
    t_enter = std::min(t_enter, std::max(ta, tb));
  }
  if (sv != 0) {
    const Scalar ta = (pv - Scalar(0.5) - cv) / sv, tb = (pv + Scalar(0.5) - cv) / sv;
    t_enter = std::min(t_enter, std::max(ta, tb));
  }
  r.t = std::clamp(t_enter, lo, hi);
  r.iu = iu;
  r.iv = iv;
}

/// One bisection step on a path inside the image, without branches (the outcomes are
/// unpredictable): the midpoint, position and object test of classify().
template <typename Scalar>
inline void bisect_step_inside(const AntipodalContext<Scalar>& cx, Scalar cu, Scalar cv, Scalar su,
                               Scalar sv, Scalar& lo, Scalar& hi, Eigen::Index& iu,
                               Eigen::Index& iv) noexcept {
  const Scalar mid = (lo + hi) / 2;
  const Eigen::Index mu = static_cast<Eigen::Index>(cu + mid * su + Scalar(0.5));
  const Eigen::Index mv = static_cast<Eigen::Index>(cv + mid * sv + Scalar(0.5));
  const bool object = object_inside(cx, mu, mv);
  // Selects by index and mask (compilers turn `?:` on these into branches).
  Scalar bounds[2] = {lo, hi};
  bounds[object ? 0 : 1] = mid;
  lo = bounds[0];
  hi = bounds[1];
  const Eigen::Index keep = -static_cast<Eigen::Index>(object);
  iu = (mu & keep) | (iu & ~keep);
  iv = (mv & keep) | (iv & ~keep);
}

/// Two bisection steps on a path inside the image at once: the first midpoint and both possible
/// second ones are classified together (3 independent loads instead of 2 dependent ones), then
/// the outcomes are selected without branches: exactly two bisect_step_inside().
template <typename Scalar>
inline void bisect_two_steps_inside(const AntipodalContext<Scalar>& cx, Scalar cu, Scalar cv,
                                    Scalar su, Scalar sv, Scalar& lo, Scalar& hi, Eigen::Index& iu,
                                    Eigen::Index& iv) noexcept {
  const Scalar m1 = (lo + hi) / 2;
  const Scalar ma = (m1 + hi) / 2;  // second midpoint when m1 is object (lo = m1)
  const Scalar mb = (lo + m1) / 2;  // ... when it is not (hi = m1)
  auto pixel = [&](Scalar m, Eigen::Index& pu, Eigen::Index& pv) {
    pu = static_cast<Eigen::Index>(cu + m * su + Scalar(0.5));
    pv = static_cast<Eigen::Index>(cv + m * sv + Scalar(0.5));
    return object_inside(cx, pu, pv);
  };
  Eigen::Index u1, v1, ua, va, ub, vb;
  const bool o1 = pixel(m1, u1, v1), oa = pixel(ma, ua, va), ob = pixel(mb, ub, vb);
  const Eigen::Index k1 = -static_cast<Eigen::Index>(o1);
  // Step 1.
  Scalar bounds[2] = {lo, hi};
  bounds[o1 ? 0 : 1] = m1;
  iu = (u1 & k1) | (iu & ~k1);
  iv = (v1 & k1) | (iv & ~k1);
  // Step 2 with the midpoint step 1 selected.
  const Scalar mids[2] = {mb, ma};
  const Scalar m2 = mids[o1 ? 1 : 0];
  const bool o2 = o1 ? oa : ob;
  const Eigen::Index u2 = (ua & k1) | (ub & ~k1), v2 = (va & k1) | (vb & ~k1);
  bounds[o2 ? 0 : 1] = m2;
  lo = bounds[0];
  hi = bounds[1];
  const Eigen::Index k2 = -static_cast<Eigen::Index>(o2);
  iu = (u2 & k2) | (iu & ~k2);
  iv = (v2 & k2) | (iv & ~k2);
}

/// Bisection of both jaws' crossings (each between its first object sample, lo, and the previous
/// sample, hi; bisection_steps halvings), then finish_contact(). When both paths are inside the
/// image the two independent chains run interleaved (their load latencies overlap).
template <typename Scalar>
void bisect_contacts(const AntipodalContext<Scalar>& cx, Scalar cu, Scalar cv, Scalar du, Scalar dv,
                     JawResult<Scalar>& j0, JawResult<Scalar>& j1) noexcept {
  const int steps = cx.options->bisection_steps;
  Scalar lo0 = j0.t, hi0 = j0.t_prev, lo1 = j1.t, hi1 = j1.t_prev;
  Eigen::Index iu0 = j0.iu, iv0 = j0.iv, iu1 = j1.iu, iv1 = j1.iv;
  const Scalar su0 = -du, sv0 = -dv;  // jaw 0: side −1
  if (j0.inside && j1.inside) {
    int b = 0;
    for (; b + 2 <= steps; b += 2) {
      bisect_two_steps_inside(cx, cu, cv, su0, sv0, lo0, hi0, iu0, iv0);
      bisect_two_steps_inside(cx, cu, cv, du, dv, lo1, hi1, iu1, iv1);
    }
    if (b < steps) {
      bisect_step_inside(cx, cu, cv, su0, sv0, lo0, hi0, iu0, iv0);
      bisect_step_inside(cx, cu, cv, du, dv, lo1, hi1, iu1, iv1);
    }
  } else {
    auto bisect = [&](Scalar su, Scalar sv, bool inside, Scalar& lo, Scalar& hi, Eigen::Index& iu,
                      Eigen::Index& iv) {
      for (int b = 0; b < steps; ++b) {
        if (inside) {
          bisect_step_inside(cx, cu, cv, su, sv, lo, hi, iu, iv);
          continue;
        }
        const Scalar mid = (lo + hi) / 2;
        const Sample<Scalar> m = classify(cx, cu + mid * su, cv + mid * sv);
        if (m.cls == SampleClass::kObject) {
          lo = mid;
          iu = m.iu;
          iv = m.iv;
        } else {
          hi = mid;
        }
      }
    };
    bisect(su0, sv0, j0.inside, lo0, hi0, iu0, iv0);
    bisect(du, dv, j1.inside, lo1, hi1, iu1, iv1);
  }
  finish_contact(cu, cv, su0, sv0, lo0, hi0, iu0, iv0, j0);
  finish_contact(cu, cv, du, dv, lo1, hi1, iu1, iv1, j1);
}

/// Evaluates the grasp at (cu, cv, theta) without refinement (inputs validated by the caller).
template <typename Scalar>
[[nodiscard]] AntipodalGrasp<Scalar> evaluate_unchecked(const AntipodalContext<Scalar>& cx,
                                                        Scalar cu, Scalar cv, Scalar theta,
                                                        Scalar score) {
  const CameraIntrinsics<Scalar>& k = *cx.k;
  const DepthRef<Scalar>& depth = *cx.depth;
  AntipodalGrasp<Scalar> g;
  g.centre = typename AntipodalGrasp<Scalar>::Vector2(cu, cv);
  g.theta = wrap_pi(theta);
  g.score = score;
  const Scalar du = std::cos(g.theta), dv = std::sin(g.theta);
  // Metric direction of the pixel axis (x-y plane of the camera frame).
  Eigen::Matrix<Scalar, 2, 1> axis_m(du / k.fx, dv / k.fy);
  axis_m.normalize();
  g.axis_3d = Vector3<Scalar>(axis_m.x(), axis_m.y(), 0);
  const Sample<Scalar> c = classify(cx, cu, cv);
  const Scalar zc = c.cls == SampleClass::kBackground || c.cls == SampleClass::kObject
                        ? depth(c.iv, c.iu)
                        : cx.background;
  const Scalar length =
      cx.half_opening * std::sqrt(k.fx * k.fx * du * du + k.fy * k.fy * dv * dv) / zc;
  g.centre_3d = Vector3<Scalar>((cu - k.cx) * zc / k.fx, (cv - k.cy) * zc / k.fy, zc);
  g.closing_depth = zc;
  g.width_px = 2 * length;
  g.width_m = cx.max_opening;
  if (c.cls == SampleClass::kOutside) {
    g.status = GraspStatus::kOutsideImage;
    return g;
  }
  if (c.cls == SampleClass::kMissing) {
    g.status = GraspStatus::kOnMissingDepth;
    return g;
  }
  if (cx.options->require_centre_on_object && c.cls != SampleClass::kObject) {
    g.status = GraspStatus::kCentreOffObject;
    return g;
  }
  JawResult<Scalar> j0 = march_jaw(cx, cu, cv, du, dv, Scalar(-1), length);
  if (j0.outcome == JawOutcome::kStartsOnObject) {  // kTooWide whatever jaw 1 meets
    g.status = GraspStatus::kTooWide;
    return g;
  }
  JawResult<Scalar> j1 = march_jaw(cx, cu, cv, du, dv, Scalar(1), length);
  if (j1.outcome == JawOutcome::kStartsOnObject) {
    g.status = GraspStatus::kTooWide;
    return g;
  }
  if (j0.outcome != JawOutcome::kContact || j1.outcome != JawOutcome::kContact) {
    g.status = GraspStatus::kNoContact;
    return g;
  }
  bisect_contacts(cx, cu, cv, du, dv, j0, j1);  // only when both jaws meet the object
  g.contacts_found = true;
  const JawResult<Scalar>* jaws[2] = {&j0, &j1};
  const Scalar sides[2] = {Scalar(-1), Scalar(1)};
  for (int i = 0; i < 2; ++i) {
    const JawResult<Scalar>& j = *jaws[i];
    const Scalar pu = cu + sides[i] * j.t * du, pv = cv + sides[i] * j.t * dv;
    const Scalar z = depth(j.iv, j.iu);
    g.contacts_px[i] = typename AntipodalGrasp<Scalar>::Vector2(pu, pv);
    g.contact_pixels[i] = Eigen::Vector2i(static_cast<int>(j.iu), static_cast<int>(j.iv));
    g.contacts[i] = Vector3<Scalar>((pu - k.cx) * z / k.fx, (pv - k.cy) * z / k.fy, z);
    Scalar nu = 0, nv = 0;
    const int nr = cx.options->normals.smoothing_radius;
    const Scalar ng = cx.options->normals.min_gradient;
    const NormalWindow nw = cx.options->normals.window;
    if (cx.normal_cache ? cx.normal_cache->get(depth, j.iu, j.iv, nr, ng, nu, nv, nw)
                        : gradient_normal_at(depth, j.iu, j.iv, nr, ng, nu, nv, nw)) {
      g.normals_px[i] = typename AntipodalGrasp<Scalar>::Vector2(nu, nv);
      Eigen::Matrix<Scalar, 2, 1> nm(nu * k.fx, nv * k.fy);
      nm.normalize();
      g.normals[i] = Vector3<Scalar>(nm.x(), nm.y(), 0);
      g.normals_valid[i] = true;
      // Jaw 0 closes along +axis, jaw 1 along −axis.
      g.cone_cosines[i] = -sides[i] * nm.dot(axis_m);
    }
  }
  g.width_px = (g.contacts_px[1] - g.contacts_px[0]).norm();
  g.width_m = (g.contacts[1] - g.contacts[0]).norm();
  g.centre_3d = (g.contacts[0] + g.contacts[1]) / 2;
  if (g.width_m > 0) g.axis_3d = (g.contacts[1] - g.contacts[0]) / g.width_m;
  g.closing_depth = g.centre_3d.z();
  if (g.width_m > cx.max_opening) {
    g.status = GraspStatus::kTooWide;
  } else if (g.normals_valid[0] && g.normals_valid[1] && g.cone_cosines[0] >= cx.cos_mu &&
             g.cone_cosines[1] >= cx.cos_mu) {
    g.status = GraspStatus::kAccepted;
  } else {
    g.status = GraspStatus::kOutsideFrictionCone;
  }
  return g;
}

/// Evaluates and refines (see refine_grasp()).
template <typename Scalar>
[[nodiscard]] AntipodalGrasp<Scalar> refine_unchecked(const AntipodalContext<Scalar>& cx,
                                                      const GraspCandidate<Scalar>& cand) {
  const CameraIntrinsics<Scalar>& k = *cx.k;
  const AntipodalOptions<Scalar>& o = *cx.options;
  AntipodalGrasp<Scalar> state = evaluate_unchecked(cx, cand.u, cand.v, cand.theta, cand.score);
  // The visited state whose own proposed update is the smallest (returned when the iteration
  // cycles among pixel configurations without reaching the tolerances).
  std::optional<AntipodalGrasp<Scalar>> best;
  Scalar best_step = std::numeric_limits<Scalar>::infinity();
  int updates = 0;
  for (int it = 0;; ++it) {
    if (!state.contacts_found || !state.normals_valid[0] || !state.normals_valid[1]) break;
    // Axis along the mean of the inward normal of contact 0 and the reversed one of contact 1.
    const Vector3<Scalar> a = state.normals[0] - state.normals[1];
    if (!(a.norm() > 0)) break;
    const Scalar theta = wrap_pi(std::atan2(a.y() * k.fy, a.x() * k.fx));
    const typename AntipodalGrasp<Scalar>::Vector2 centre =
        o.recentre ? typename AntipodalGrasp<Scalar>::Vector2(
                         (state.contacts_px[0] + state.contacts_px[1]) / 2)
                   : state.centre;
    const Scalar dtheta = std::abs(std::remainder(theta - state.theta, static_cast<Scalar>(kPi)));
    const Scalar dcentre = (centre - state.centre).norm();
    if (dtheta <= o.angle_tolerance && dcentre <= o.centre_tolerance) {
      state.converged = true;
      break;
    }
    if (it >= o.max_iterations) break;
    // Size of the proposal in pixels at the contacts: |Δc| + |Δθ| · width / 2.
    const Scalar step = dcentre + dtheta * state.width_px / 2;
    if (step < best_step && state.status == GraspStatus::kAccepted) {
      best_step = step;
      best = state;
      best->iterations = updates;
    }
    AntipodalGrasp<Scalar> next = evaluate_unchecked(cx, centre.x(), centre.y(), theta, cand.score);
    if (state.status == GraspStatus::kAccepted && next.status != GraspStatus::kAccepted) {
      // Never trade an accepted grasp for a rejected one: the current state is kept (and a
      // second refinement proposes the same update and keeps it again: idempotent).
      state.converged = true;
      break;
    }
    state = next;
    ++updates;
  }
  state.iterations = updates;
  if (o.max_iterations == 0) state.converged = true;
  if (!state.converged && best) return *best;
  return state;
}

template <typename Scalar>
[[nodiscard]] AntipodalContext<Scalar> make_context(const CameraIntrinsics<Scalar>& intrinsics,
                                                    const DepthRef<Scalar>& depth,
                                                    const GripperModel<Scalar>& gripper,
                                                    const AntipodalOptions<Scalar>& options,
                                                    const char* fn) {
  check_image_and_intrinsics(intrinsics, depth, fn);
  check_gripper(gripper, fn);
  check_antipodal_options(options, fn);
  AntipodalContext<Scalar> cx;
  cx.k = &intrinsics;
  cx.depth = &depth;
  if (options.background_depth) {
    cx.background = *options.background_depth;
  } else {
    require(depth.size() > 0, fn, "empty depth image");
    cx.background = static_cast<Scalar>(background_depth(depth));
  }
  cx.object_below = cx.background - options.contact_threshold;
  cx.half_opening = gripper.max_opening / 2;
  cx.max_opening = gripper.max_opening;
  cx.cos_mu = Scalar(1) / std::sqrt(Scalar(1) + options.friction * options.friction);
  cx.options = &options;
  cx.data = depth.data();
  cx.stride = depth.outerStride();
  cx.cols = static_cast<Scalar>(depth.cols());
  cx.rows = static_cast<Scalar>(depth.rows());
  cx.float_index = depth.rows() * depth.outerStride() <= (Eigen::Index(1) << 24);
#if defined(GRASPKIT_NORMALS_AVX2_DISPATCH)
  cx.avx2 = cpu_has_avx2();
#endif
  return cx;
}

}  // namespace detail

/// Evaluates one grasp with the antipodal test, without refinement (see the file comment for
/// the march). Width = 3-D distance of the back-projected contacts (rejected above
/// gripper.max_opening); accepted iff both inward 2-D normals, lifted to the metric x-y plane,
/// make cosines ≥ 1/sqrt(1 + μ²) with their jaw's closing direction.
/// @param intrinsics pinhole intrinsics; width × height must equal the image size.
/// @param depth H × W row-major depth (metres); Eigen::Map accepted without copy.
/// @param candidate centre (u, v), angle θ, score.
/// @throws std::invalid_argument for invalid intrinsics (named), an empty image, a size mismatch,
///         a non-finite candidate entry or |θ| > 2π, μ < 0, max_opening or finger_width ≤ 0, or
///         any invalid option (named with its value).
template <typename Scalar>
[[nodiscard]] AntipodalGrasp<Scalar> evaluate_grasp(
    const CameraIntrinsics<Scalar>& intrinsics,
    const Eigen::Ref<const ImageX<detail::type_identity_t<Scalar>>>& depth,
    const GraspCandidate<detail::type_identity_t<Scalar>>& candidate,
    const GripperModel<detail::type_identity_t<Scalar>>& gripper = {},
    const AntipodalOptions<detail::type_identity_t<Scalar>>& options = {}) {
  constexpr const char* kFn = "graspkit::evaluate_grasp";
  const auto cx = detail::make_context<Scalar>(intrinsics, depth, gripper, options, kFn);
  detail::check_candidate(candidate, 0, kFn);
  return detail::evaluate_unchecked(cx, candidate.u, candidate.v, candidate.theta, candidate.score);
}

/// Evaluates one candidate, then refines its axis toward the contact normals: while both
/// contacts and normals exist, θ' = the angle of n_0 − n_1 (the mean of the inward normal of
/// contact 0 and the reversed inward normal of contact 1, metric x-y plane, mapped back to
/// pixels), c' = the contacts' midpoint (options.recentre), re-march; stop at the fixed point
/// (|Δθ| mod π ≤ angle_tolerance and |Δc| ≤ centre_tolerance, `converged` = true), when an
/// accepted grasp would become rejected (the accepted one is kept, `converged` = true), when
/// contacts or normals are lost, or after max_iterations updates. A converged result is a fixed
/// point: refining it again returns it unchanged (idempotent).
/// @throws std::invalid_argument as evaluate_grasp().
template <typename Scalar>
[[nodiscard]] AntipodalGrasp<Scalar> refine_grasp(
    const CameraIntrinsics<Scalar>& intrinsics,
    const Eigen::Ref<const ImageX<detail::type_identity_t<Scalar>>>& depth,
    const GraspCandidate<detail::type_identity_t<Scalar>>& candidate,
    const GripperModel<detail::type_identity_t<Scalar>>& gripper = {},
    const AntipodalOptions<detail::type_identity_t<Scalar>>& options = {}) {
  constexpr const char* kFn = "graspkit::refine_grasp";
  auto cx = detail::make_context<Scalar>(intrinsics, depth, gripper, options, kFn);
  detail::NormalCache<Scalar> cache(64);  // the re-marches revisit the same contact pixels
  cx.normal_cache = &cache;
  detail::check_candidate(candidate, 0, kFn);
  return detail::refine_unchecked(cx, candidate);
}

/// Refines every candidate (refine_grasp()) and selects the best: the accepted grasp with the
/// highest candidate score (ties: the lowest index), else — selection kFallback — the
/// highest-scoring candidate evaluated at its ORIGINAL centre and axis (not refined; its status
/// says why it failed). All inputs are validated once; the cost is O(1) per candidate plus one
/// O(W·H) background estimate when options.background_depth is not set.
/// @return per-candidate refined grasps in input order, and the selection.
/// @throws std::invalid_argument as evaluate_grasp(); a bad candidate is named by its index.
template <typename Scalar>
[[nodiscard]] AntipodalResult<Scalar> refine_grasps(
    const CameraIntrinsics<Scalar>& intrinsics,
    const Eigen::Ref<const ImageX<detail::type_identity_t<Scalar>>>& depth,
    const std::vector<GraspCandidate<detail::type_identity_t<Scalar>>>& candidates,
    const GripperModel<detail::type_identity_t<Scalar>>& gripper = {},
    const AntipodalOptions<detail::type_identity_t<Scalar>>& options = {}) {
  constexpr const char* kFn = "graspkit::refine_grasps";
  auto cx = detail::make_context<Scalar>(intrinsics, depth, gripper, options, kFn);
  // Contact normals are computed once per pixel for all candidates (bit-identical values).
  detail::NormalCache<Scalar> cache;
  cx.normal_cache = &cache;
  for (std::size_t i = 0; i < candidates.size(); ++i)
    detail::check_candidate(candidates[i], i, kFn);
  AntipodalResult<Scalar> result;
  result.grasps.reserve(candidates.size());
  std::optional<std::size_t> best_accepted, best_any;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    result.grasps.push_back(detail::refine_unchecked(cx, candidates[i]));
    if (!best_any || candidates[i].score > candidates[*best_any].score) best_any = i;
    if (result.grasps[i].status == GraspStatus::kAccepted &&
        (!best_accepted || candidates[i].score > candidates[*best_accepted].score)) {
      best_accepted = i;
    }
  }
  if (best_accepted) {
    result.selection = GraspSelection::kAccepted;
    result.best_index = *best_accepted;
    result.best = result.grasps[*best_accepted];
  } else if (best_any) {
    result.selection = GraspSelection::kFallback;
    result.best_index = *best_any;
    const GraspCandidate<Scalar>& c = candidates[*best_any];
    result.best = detail::evaluate_unchecked(cx, c.u, c.v, c.theta, c.score);
    result.best.converged = false;
  }
  return result;
}

}  // namespace graspkit
