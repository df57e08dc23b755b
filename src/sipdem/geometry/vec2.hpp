#pragma once
// A small 2D vector value type for hot loops: load into locals, compute, write back.
#include <cmath>

namespace sipdem {

struct Vec2 {
  double x = 0.0;
  double y = 0.0;

  constexpr Vec2 operator+(Vec2 o) const { return {x + o.x, y + o.y}; }
  constexpr Vec2 operator-(Vec2 o) const { return {x - o.x, y - o.y}; }
  constexpr Vec2 operator-() const { return {-x, -y}; }
  constexpr Vec2 operator*(double s) const { return {x * s, y * s}; }
  constexpr Vec2& operator+=(Vec2 o) { x += o.x; y += o.y; return *this; }
  constexpr Vec2& operator-=(Vec2 o) { x -= o.x; y -= o.y; return *this; }
};

constexpr Vec2 operator*(double s, Vec2 v) { return {s * v.x, s * v.y}; }
constexpr double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
// z-component of the 3D cross product: the 2D "torque" of b applied at lever a.
constexpr double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
// omega (about z) cross r: the velocity of a point at lever r on a body spinning at omega.
constexpr Vec2 cross(double omega, Vec2 r) { return {-omega * r.y, omega * r.x}; }
// Left-hand perpendicular: rotates v by +90 degrees, so cross(n, perp(n)) = |n|^2.
constexpr Vec2 perp(Vec2 v) { return {-v.y, v.x}; }
inline double norm(Vec2 v) { return std::sqrt(dot(v, v)); }
inline Vec2 rotate(Vec2 v, double c, double s) { return {c * v.x - s * v.y, s * v.x + c * v.y}; }
inline Vec2 rotate(Vec2 v, double angle) { return rotate(v, std::cos(angle), std::sin(angle)); }

}  // namespace sipdem
