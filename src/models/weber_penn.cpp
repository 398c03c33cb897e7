#include "models/weber_penn.hpp"

#include "scatter/random.hpp"

#include <algorithm>
#include <cmath>

namespace macchia::models {

double shapeRatio(CrownShape shape, double r) {
  r = std::clamp(r, 0.0, 1.0);
  switch (shape) {
  case CrownShape::Conical:
    return 0.2 + 0.8 * r;
  case CrownShape::Spherical:
    return 0.2 + 0.8 * std::sin(M_PI * r);
  case CrownShape::Hemispherical:
    return 0.2 + 0.8 * std::sin(0.5 * M_PI * r);
  case CrownShape::Cylindrical:
    return 1.0;
  case CrownShape::TaperedCylindrical:
    return 0.5 + 0.5 * r;
  case CrownShape::Flame:
    return r <= 0.7 ? r / 0.7 : (1.0 - r) / 0.3;
  case CrownShape::InverseConical:
    return 1.0 - 0.8 * r;
  case CrownShape::TendFlame:
    return r <= 0.7 ? 0.5 + 0.5 * r / 0.7 : 0.5 + 0.5 * (1.0 - r) / 0.3;
  }
  return 1.0;
}

namespace {

struct V3 {
  double x = 0, y = 0, z = 0;
};
V3 operator+(V3 a, V3 b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
V3 operator-(V3 a, V3 b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
V3 operator*(V3 a, double s) {
  return {a.x * s, a.y * s, a.z * s};
}
double dot(V3 a, V3 b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
V3 cross(V3 a, V3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
V3 normalised(V3 a) {
  const double l = std::sqrt(dot(a, a));
  return l > 1e-12 ? a * (1.0 / l) : V3{0, 0, 1};
}
// Rodrigues: v turned by `angle` radians about the unit `axis`.
V3 turned(V3 v, V3 axis, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return v * c + cross(axis, v) * s + axis * (dot(axis, v) * (1 - c));
}

// A stem's turtle: its direction and a side axis across it.
struct Frame {
  V3 dir{0, 0, 1}, side{1, 0, 0};
  Frame turnedAbout(V3 axis, double angle) const {
    Frame f{normalised(turned(dir, axis, angle)), turned(side, axis, angle)};
    f.side = normalised(f.side - f.dir * dot(f.side, f.dir)); // stays orthonormal
    return f;
  }
};

double deg(double d) {
  return d * M_PI / 180.0;
}

// A vertex colour byte for a linear factor (colours are sRGB-coded; the
// renderer and glTF viewers linearise them).
std::uint8_t srgbByte(double linear) {
  return std::uint8_t(std::lround(255.0 * std::pow(std::clamp(linear, 0.0, 1.0), 1.0 / 2.2)));
}

struct Card {
  V3 base, dir, across; // attached at `base`, growing along `dir`; `across` spans its width
  double length = 0, width = 0, shade = 1;
};

struct TubeRing {
  V3 centre;
  Frame frame;
  double radius = 0, along = 0; // distance from the stem's start
};

class Grower {
public:
  Grower(const TreeParams& p, std::uint64_t seed, int detail, std::array<std::uint8_t, 3> tint)
      : p_(p)
      , rng_(seed, 11)
      , detail_(detail)
      , tint_(tint) {}

  PlantMesh grow() {
    const int stems = std::max(1, p_.stems);
    const double turn0 = rng_.uniform(0, 2 * M_PI);
    for (int s = 0; s < stems; ++s) {
      const double length = stems == 1 ? 1.0 : rng_.uniform(0.8, 1.0);
      const double around = turn0 + 2 * M_PI * (s + rng_.uniform(-0.3, 0.3)) / stems;
      const double lean = deg(p_.stemSpreadDeg) * (stems == 1 ? 1.0 : rng_.uniform(0.6, 1.2));
      Frame f;
      const V3 axis{std::cos(around), std::sin(around), 0};
      f = f.turnedAbout(axis, lean);
      stem(0, {0, 0, 0}, f, length, p_.ratio * length, p_.level[0].curveRes,
           length / p_.level[0].curveRes, length, 0.0, 0.0);
    }
    emitCards();
    return std::move(mesh_);
  }

private:
  // Grows a stem of `level` from `start` with `segments` segments of `segLen`;
  // `length` is the whole stem's (a clone continues its parent's), `parentLength`
  // and `offset` where it sits on its parent.
  void stem(int level, V3 start, Frame f, double length, double radius, int segments, double segLen,
            double parentLength, double offset, double splitCarry) {
    const StemLevel& lv = p_.level[std::size_t(level)];
    const int res = std::max(1, lv.curveRes);
    std::vector<TubeRing> rings;
    rings.push_back({start, f, radiusAt(level, radius, length, segLen * (res - segments)),
                     segLen * (res - segments)});
    Frame cur = f;
    V3 at = start;
    for (int i = res - segments; i < res; ++i) {
      // Curvature: the paper's nCurve over the first half, nCurveBack over the second.
      double bend = lv.curveBack == 0.0 ? lv.curve / res
                                        : (i < (res + 1) / 2 ? lv.curve : lv.curveBack) /
                                              std::max(1, (res + 1) / 2);
      bend += rng_.uniform(-1, 1) * lv.curveV / res;
      cur = cur.turnedAbout(cur.side, deg(bend));
      if (level >= 1 && p_.attractionUp != 0.0) { // towards the sky or down
        const V3 up{0, 0, 1};
        const V3 tilt = up - cur.dir * dot(up, cur.dir);
        Frame t = cur;
        t.dir = normalised(cur.dir + tilt * (p_.attractionUp * 0.5 / res));
        t.side = normalised(t.side - t.dir * dot(t.side, t.dir));
        cur = t;
      }
      // Splits (clones): the paper's nSegSplits, its error carried along.
      // Only in a stem's lower half, never at a piece's first segment (a
      // clone would split where it starts, for ever).
      const bool maySplit = i > res - segments && 2 * i <= res;
      splitCarry += maySplit ? lv.segSplits : 0.0;
      const int clones = maySplit ? int(splitCarry) : 0;
      splitCarry -= clones;
      if (clones > 0) {
        const double around = rng_.uniform(0, 2 * M_PI);
        for (int c = 0; c < clones; ++c) {
          const double a = around + 2 * M_PI * (c + 1) / (clones + 1);
          const V3 axis = turned(cur.side, cur.dir, a);
          const Frame cf = cur.turnedAbout(axis, deg(lv.splitAngle * rng_.uniform(0.8, 1.2)));
          stem(level, at, cf, length, radius, res - i, segLen, parentLength, offset, splitCarry);
        }
        cur = cur.turnedAbout(turned(cur.side, cur.dir, around), -deg(0.5 * lv.splitAngle));
      }
      at = at + cur.dir * segLen;
      rings.push_back(
          {at, cur, radiusAt(level, radius, length, segLen * (i + 1)), segLen * (i + 1)});
    }
    const double shade = rng_.uniform(0.85, 1.0); // drawn at every detail: one skeleton
    if (keepsTube(level)) tube(sidesOf(level), shade, rings);

    // Children along this piece, in proportion to its share of the stem.
    const double pieceStart = rings.front().along, pieceEnd = rings.back().along;
    const double share = (pieceEnd - pieceStart) / std::max(1e-9, length);
    const bool last = level + 1 >= p_.levels;
    if (last) {
      leaves(rings, length, parentLength, offset, share);
      return;
    }
    const StemLevel& child = p_.level[std::size_t(level + 1)];
    double wanted;
    if (level == 0)
      wanted = child.branches;
    else if (level == 1)
      wanted = child.branches * (0.2 + 0.8 * (length / std::max(1e-9, parentLength)) /
                                           std::max(0.05, p_.level[1].length));
    else
      wanted = child.branches * (1.0 - 0.5 * offset / std::max(1e-9, parentLength));
    const double base = level == 0 ? p_.baseSize * length : 0.0;
    const double from = std::max(pieceStart, base);
    if (from >= pieceEnd) return;
    const int n = std::max(0, int(std::lround(wanted * share * (pieceEnd - from) /
                                              std::max(1e-9, pieceEnd - pieceStart))));
    double rot = rng_.uniform(0, 360);
    for (int k = 0; k < n; ++k) {
      const double o = from + (pieceEnd - from) * (k + rng_.uniform(0.2, 0.8)) / n;
      const TubeRing r = ringAt(rings, o);
      rot += child.rotate + rng_.uniform(-1, 1) * child.rotateV;
      const double down = child.downAngle + rng_.uniform(-1, 1) * child.downAngleV;
      const V3 side = turned(r.frame.side, r.frame.dir, deg(rot));
      Frame cf{r.frame.dir, side};
      cf = cf.turnedAbout(side, deg(down));
      const double maxLen = std::max(0.0, child.length + rng_.uniform(-1, 1) * child.lengthV);
      double len;
      if (level == 0) {
        const double crown = std::max(1e-9, length - base);
        len = length * maxLen * shapeRatio(p_.shape, (length - o) / crown);
      } else {
        len = maxLen * (length - 0.6 * o);
      }
      if (len <= 1e-4) continue;
      const double rad = std::min(radius * std::pow(len / length, p_.ratioPower), r.radius * 0.9);
      const int segs = std::max(1, child.curveRes);
      stem(level + 1, r.centre, cf, len, std::max(rad, 1e-4), segs, len / segs, length, o, 0.0);
    }
  }

  double radiusAt(int level, double r0, double length, double along) const {
    const double t = std::clamp(along / std::max(1e-9, length), 0.0, 1.0);
    double r = r0 * (1.0 - 0.9 * p_.level[std::size_t(level)].taper * t);
    if (level == 0) { // the paper's flare at the trunk's base
      const double y = std::max(0.0, 1.0 - 8.0 * t);
      r *= 1.0 + p_.flare * (std::pow(100.0, y) - 1.0) / 100.0;
    }
    return r;
  }

  static TubeRing ringAt(const std::vector<TubeRing>& rings, double along) {
    for (std::size_t k = 1; k < rings.size(); ++k)
      if (along <= rings[k].along || k + 1 == rings.size()) {
        const TubeRing& a = rings[k - 1];
        const TubeRing& b = rings[k];
        const double t =
            std::clamp((along - a.along) / std::max(1e-9, b.along - a.along), 0.0, 1.0);
        return {a.centre + (b.centre - a.centre) * t, b.frame, a.radius + (b.radius - a.radius) * t,
                along};
      }
    return rings.back();
  }

  // Leaf cards on a last-level stem: the paper's Leaves, tapered along its parent.
  void leaves(const std::vector<TubeRing>& rings, double length, double parentLength, double offset,
              double share) {
    const double ratio = parentLength > 0 ? offset / parentLength : 1.0;
    const int n = std::max(
        1, int(std::lround(p_.leaves * share * shapeRatio(CrownShape::TaperedCylindrical, ratio))));
    double rot = rng_.uniform(0, 360);
    const double from = std::max(rings.front().along, 0.3 * length);
    const double to = rings.back().along;
    for (int k = 0; k < n; ++k) {
      const double o = to <= from ? to : from + (to - from) * (k + rng_.uniform(0.1, 0.9)) / n;
      const TubeRing r = ringAt(rings, o);
      rot += 137.5 + rng_.uniform(-20, 20);
      const V3 side = turned(r.frame.side, r.frame.dir, deg(rot));
      const Frame cf = Frame{r.frame.dir, side}.turnedAbout(side, deg(rng_.uniform(30, 70)));
      Card c;
      c.base = r.centre;
      c.dir = cf.dir;
      c.across = normalised(cross(cf.dir, turned(side, cf.dir, deg(rng_.uniform(-30, 30)))));
      c.length = p_.leafScale * rng_.uniform(0.8, 1.2);
      c.width = c.length * p_.leafScaleX;
      c.shade = rng_.uniform(0.82, 1.0);
      cards_.push_back(c);
    }
  }

  // The leaf-bearing twigs are drawn on the cards, never as tubes; the
  // coarser details keep only the trunk or stems.
  bool keepsTube(int level) const { return level == 0 || (detail_ >= 2 && level <= p_.levels - 2); }

  int sidesOf(int level) const {
    if (level == 0)
      return detail_ == 2   ? std::max(3, p_.tubeSides)
             : detail_ == 1 ? std::max(4, p_.tubeSides - 2)
                            : 3;
    return detail_ == 2 && level == 1 ? 4 : 3;
  }

  void tube(int sides, double shade, const std::vector<TubeRing>& all) {
    // The coarsest detail bends at every other ring.
    std::vector<TubeRing> rings;
    for (std::size_t i = 0; i < all.size(); ++i)
      if (detail_ > 0 || i % 2 == 0 || i + 1 == all.size()) rings.push_back(all[i]);
    const auto base = std::uint32_t(mesh_.positions.size());
    // Square texels: the texture's width round the stem, repeated along it.
    const double around = 2 * M_PI * std::max(1e-6, rings.front().radius);
    for (const TubeRing& r : rings) {
      const V3 other = cross(r.frame.dir, r.frame.side);
      for (int k = 0; k <= sides; ++k) { // the seam twice: u runs 0..1
        const double a = 2 * M_PI * k / sides;
        const V3 n = r.frame.side * std::cos(a) + other * std::sin(a);
        const V3 p = r.centre + n * r.radius;
        mesh_.positions.push_back({float(p.x), float(p.y), float(p.z)});
        mesh_.normals.push_back({float(n.x), float(n.y), float(n.z)});
        const auto c = srgbByte(shade * (0.9 + 0.1 * std::cos(a)));
        mesh_.colours.push_back({c, c, c});
        mesh_.uvs.push_back({float(k) / float(sides), float(r.along / around)});
        mesh_.materials.push_back(Material::Bark);
      }
    }
    const auto ring = std::uint32_t(sides + 1);
    for (std::uint32_t i = 0; i + 1 < rings.size(); ++i)
      for (std::uint32_t k = 0; k < std::uint32_t(sides); ++k) {
        const std::uint32_t a = base + i * ring + k, b = a + 1, c = a + ring, d = c + 1;
        mesh_.indices.insert(mesh_.indices.end(), {a, b, d, a, d, c});
      }
  }

  // The cards at this detail: every one at 2, every 3rd (1.7 x) at 1, every
  // 10th (3.2 x) at 0, so a coarse crown covers about what the fine one does.
  // Their normals point out of the crown (a crown lit as a volume, not as
  // flat cards), and cards deep inside are darker.
  void emitCards() {
    if (cards_.empty()) return;
    V3 centre;
    for (const Card& c : cards_)
      centre = centre + c.base;
    centre = centre * (1.0 / double(cards_.size()));
    double far = 1e-9;
    for (const Card& c : cards_)
      far = std::max(far, std::sqrt(dot(c.base - centre, c.base - centre)));
    const int every = detail_ >= 2 ? 1 : detail_ == 1 ? 3 : 10;
    const double grow = std::sqrt(double(every));
    for (std::size_t i = 0; i < cards_.size(); i += std::size_t(every)) {
      const Card& c = cards_[i];
      // A larger card grows round its centre, moved inwards so its outer
      // edge stays about where the fine card's was (no taller coarse crowns).
      const double L = c.length * grow, W = c.width * grow;
      const V3 fine = c.base + c.dir * (0.5 * c.length);
      const V3 out = normalised(fine - centre);
      const V3 mid = fine - out * (0.5 * (L - c.length));
      const double depth = std::sqrt(dot(fine - centre, fine - centre)) / far;
      const double k = c.shade * (0.6 + 0.4 * std::pow(std::clamp(depth, 0.0, 1.0), 0.7)) *
                       (0.92 + 0.08 * out.z);
      const auto base = std::uint32_t(mesh_.positions.size());
      const V3 foot = mid - c.dir * (0.5 * L);
      const V3 corners[4] = {foot - c.across * (0.5 * W), foot + c.across * (0.5 * W),
                             foot + c.across * (0.5 * W) + c.dir * L,
                             foot - c.across * (0.5 * W) + c.dir * L};
      const float uv[4][2] = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
      for (int v = 0; v < 4; ++v) {
        mesh_.positions.push_back({float(corners[v].x), float(corners[v].y), float(corners[v].z)});
        mesh_.normals.push_back({float(out.x), float(out.y), float(out.z)});
        std::array<std::uint8_t, 3> col;
        for (int ch = 0; ch < 3; ++ch)
          col[std::size_t(ch)] = srgbByte(k * (0.8 + 0.2 * tint_[std::size_t(ch)] / 255.0));
        mesh_.colours.push_back(col);
        mesh_.uvs.push_back({uv[v][0], uv[v][1]});
        mesh_.materials.push_back(Material::Leaves);
      }
      mesh_.indices.insert(mesh_.indices.end(),
                           {base, base + 1, base + 2, base, base + 2, base + 3});
    }
  }

  const TreeParams& p_;
  scatter::Pcg32 rng_;
  int detail_;
  std::array<std::uint8_t, 3> tint_;
  std::vector<Card> cards_;
  PlantMesh mesh_;
};

} // namespace

PlantMesh growWeberPenn(const TreeParams& p, std::uint64_t seed, int detail,
                        std::array<std::uint8_t, 3> leafTint) {
  return Grower(p, seed, std::clamp(detail, 0, 2), leafTint).grow();
}

} // namespace macchia::models
