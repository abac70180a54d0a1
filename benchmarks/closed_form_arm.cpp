// The yardstick of the whole-process row in benchmarks/README.md: the two-link arm of
// diagrams/robots/planar2.json in closed form, computed-torque control, RK4 at h = 1 ms over 60 s;
// the controller's model and the plant evaluated separately (as the diagram does), the desired
// trajectory at every stage (the diagram holds it over a step: a little less work). q, qd, e, tau,
// q_d, qd_d are kept per step in memory; with an argument DIR they are written after the run as
// the diagram's six CSV logs (t and two values a row, printf's %.17g by std::to_chars).
#include <array>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>
struct Arm { double m1 = 5, m2 = 3, a1 = 1, l1 = 0.5, l2 = 0.5, I1 = 5 * 1.0012 / 12, I2 = 3 * 1.0012 / 12, g = 9.81; };
static void Bh(const Arm& a, const double* q, const double* qd, double B[4], double h[2]) {
  const double c2 = std::cos(q[1]), s2 = std::sin(q[1]);
  B[0] = a.I1 + a.m1 * a.l1 * a.l1 + a.I2 + a.m2 * (a.a1 * a.a1 + a.l2 * a.l2 + 2 * a.a1 * a.l2 * c2);
  B[1] = B[2] = a.I2 + a.m2 * (a.l2 * a.l2 + a.a1 * a.l2 * c2);
  B[3] = a.I2 + a.m2 * a.l2 * a.l2;
  const double hh = -a.m2 * a.a1 * a.l2 * s2, c1 = std::cos(q[0]), c12 = std::cos(q[0] + q[1]);
  h[0] = hh * (2 * qd[0] * qd[1] + qd[1] * qd[1]) + (a.m1 * a.l1 + a.m2 * a.a1) * a.g * c1 + a.m2 * a.l2 * a.g * c12;
  h[1] = -hh * qd[0] * qd[0] + a.m2 * a.l2 * a.g * c12;
}
static const double qi[2] = {-M_PI / 2, 0}, qf[2] = {0, M_PI / 2}, t1 = 2, kp = 100, kv = 20;
static void desired(double t, double* p, double* v, double* acc) {
  const double s = std::fmin(std::fmax(t / t1, 0.0), 1.0), in = t <= t1 ? 1 : 0;  // the cubic's own values at 0 and t1
  for (int i = 0; i < 2; ++i) {
    const double d = qf[i] - qi[i];
    p[i] = qi[i] + d * (3 * s * s - 2 * s * s * s);
    v[i] = d * (6 * s - 6 * s * s) / t1 * in;
    acc[i] = d * (6 - 12 * s) / (t1 * t1) * in;
  }
}
static Arm model, plant;
static void f(double t, const double* x, double* dx, double* tau_out) {
  double p[2], v[2], a[2]; desired(t, p, v, a);
  double tp[2]; for (int i = 0; i < 2; ++i) tp[i] = a[i] + kv * (v[i] - x[2 + i]) + kp * (p[i] - x[i]);
  double B[4], h[2]; Bh(model, x, x + 2, B, h);
  double tau[2] = {B[0] * tp[0] + B[2] * tp[1] + h[0], B[1] * tp[0] + B[3] * tp[1] + h[1]};
  double Bp[4], hp[2]; Bh(plant, x, x + 2, Bp, hp);
  const double r0 = tau[0] - hp[0], r1 = tau[1] - hp[1];
  const double l00 = std::sqrt(Bp[0]), l10 = Bp[1] / l00, l11 = std::sqrt(Bp[3] - l10 * l10);
  double y0 = r0 / l00, y1 = (r1 - l10 * y0) / l11;
  y1 /= l11; y0 = (y0 - l10 * y1) / l00;
  dx[0] = x[2]; dx[1] = x[3]; dx[2] = y0; dx[3] = y1;
  if (tau_out) { tau_out[0] = tau[0]; tau_out[1] = tau[1]; }
}
//   build-bench/benchmarks/closed_form_arm [DIR]
int main(int argc, char** argv) {
  const long steps = 60000; const double h = 0.001;
  std::vector<std::array<double, 13>> log(steps + 1);
  auto start = std::chrono::steady_clock::now();
  double x[4] = {qi[0], qi[1], 0, 0};
  for (long k = 0; k <= steps; ++k) {
    const double t = k * h;
    double k1[4], k2[4], k3[4], k4[4], xi[4], tau[2], p[2], v[2], a[2];
    f(t, x, k1, tau);
    desired(t, p, v, a);
    log[k] = {t, p[0], p[1], v[0], v[1], x[0], x[1], x[2], x[3], p[0] - x[0], p[1] - x[1], tau[0], tau[1]};
    if (k == steps) break;
    for (int i = 0; i < 4; ++i) xi[i] = x[i] + h / 2 * k1[i];
    f(t + h / 2, xi, k2, nullptr);
    for (int i = 0; i < 4; ++i) xi[i] = x[i] + h / 2 * k2[i];
    f(t + h / 2, xi, k3, nullptr);
    for (int i = 0; i < 4; ++i) xi[i] = x[i] + h * k3[i];
    f(t + h, xi, k4, nullptr);
    for (int i = 0; i < 4; ++i) x[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  }
  if (argc > 1) {
    const char* names[6] = {"log_q_desired", "log_qd_desired", "log_q", "log_qd", "log_error", "log_tau"};
    const char* headers[6] = {"t,q1_d,q2_d", "t,qd1_d,qd2_d", "t,q1,q2", "t,qd1,qd2", "t,e1,e2", "t,tau1,tau2"};
    const int columns[6] = {1, 3, 5, 7, 9, 11};
    for (int f = 0; f < 6; ++f) {
      std::FILE* out = std::fopen((std::string(argv[1]) + "/" + names[f] + ".csv").c_str(), "w");
      std::fprintf(out, "%s\n", headers[f]);
      char line[128];
      for (const auto& row : log) {
        char* p = line;
        for (int c : {0, columns[f], columns[f] + 1}) {
          if (p != line) *p++ = ',';
          p = std::to_chars(p, line + sizeof line, row[c], std::chars_format::general, 17).ptr;
        }
        *p++ = '\n';
        std::fwrite(line, 1, static_cast<std::size_t>(p - line), out);
      }
      std::fclose(out);
    }
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("%.3f us per step, q(60) = %.6f %.6f, err %.3g\n", s / steps * 1e6, x[0], x[1], log[steps][9]);
}
