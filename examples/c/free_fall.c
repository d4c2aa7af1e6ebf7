/* Free fall of a rigid cylinder coupled with the plunge FMU through the FMI 2.0 C API of libplunge.so.
 *
 * The same coupling as examples/python/free_fall.py: the body (2 translational degrees of freedom,
 * gravity, the FMU's force_mean) is integrated here with a constant acceleration a over each
 * communication step, and that trajectory (x + v s + a s^2/2) is prescribed to the FMU. Schemes:
 *   explicit    a_n = F_{n-1}/m + g
 *   added-mass  (m + m_a) a_n = F_{n-1} + m_a a_{n-1} + m g, m_a = 1.5 x the largest `added_mass` of the
 *               last 10 steps (an added mass that errs high only damps; one that errs low diverges)
 *   implicit    fixed-point iterations per step with rollback (fmi2GetFMUstate / fmi2SetFMUstate),
 *               Aitken relaxation per axis kept in (0, 1] and inside the bracket of accelerations known to
 *               be too low / too high, until |F/m + g - a| <= 1e-3 max(|a|, g) or the bracket closes
 *               on a jump of the force (then the body follows the force of the last iterate)
 *
 * Usage: free_fall RESOURCES_FOLDER GUID [SCHEME] [DENSITY] [DX] [T_END] [STEP] [Y0] [VY0]
 *   defaults: implicit 500 0.01 0.65 0.001 0.855 0.0 (release from rest, 0.5 m above the water)
 * Prints one line per 10 steps (t, y, vy, penetration, force_mean.y, added_mass, iterations) and a
 * closing line; exits 0 if the run reached T_END or stopped cleanly before floor/wall contact. */
#include "plunge_fmu_setup.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define GRAVITY 9.81
#define RADIUS 0.055
#define MAX_ITERATIONS 50
#define RTOL 1e-3
#define WINDOW 10

#define PI 3.14159265358979323846

#define CHECK(call)                                                              \
    do {                                                                         \
        fmi2Status s_ = (call);                                                  \
        if (s_ > fmi2Warning) {                                                  \
            fprintf(stderr, "%s returned %d at t = %.4f s\n", #call, (int)s_, t); \
            status = 1;                                                          \
            goto done;                                                           \
        }                                                                        \
    } while (0)

/* Sets the kinematics at the step start and steps; reads force_mean and added_mass. */
static fmi2Status coupled_step(fmi2Component c, double t, double h, const double p[2], const double v[2],
                               const double a[2], double force[2], double *added_mass) {
    const fmi2ValueReference in[] = {PLUNGE_VARIABLE_BODY_X,  PLUNGE_VARIABLE_BODY_Y,  PLUNGE_VARIABLE_BODY_VX,
                                     PLUNGE_VARIABLE_BODY_VY, PLUNGE_VARIABLE_BODY_AX, PLUNGE_VARIABLE_BODY_AY};
    const fmi2ValueReference out[] = {PLUNGE_VARIABLE_FORCE_MEAN_X, PLUNGE_VARIABLE_FORCE_MEAN_Y,
                                      PLUNGE_VARIABLE_ADDED_MASS};
    fmi2Real input[6], output[3];
    fmi2Status s;
    input[0] = p[0], input[1] = p[1], input[2] = v[0], input[3] = v[1], input[4] = a[0], input[5] = a[1];
    if ((s = fmi2SetReal(c, in, 6, input)) > fmi2Warning) return s;
    if ((s = fmi2DoStep(c, t, h, fmi2True)) > fmi2Warning) return s;
    if ((s = fmi2GetReal(c, out, 3, output)) > fmi2Warning) return s;
    force[0] = output[0], force[1] = output[1];
    *added_mass = output[2] > 0 ? output[2] : 0.0;
    return fmi2OK;
}

static double norm(const double x[2]) { return sqrt(x[0] * x[0] + x[1] * x[1]); }

int main(int argc, char **argv) {
    const char *scheme = argc > 3 ? argv[3] : "implicit";
    const double density = argc > 4 ? atof(argv[4]) : 500.0;
    const double dx = argc > 5 ? atof(argv[5]) : 0.01;
    const double t_end = argc > 6 ? atof(argv[6]) : 0.65;
    const double h = argc > 7 ? atof(argv[7]) : 0.001;
    const double y0 = argc > 8 ? atof(argv[8]) : 0.855;
    const double vy0 = argc > 9 ? atof(argv[9]) : 0.0;
    const double m = density * PI * RADIUS * RADIUS, g[2] = {0.0, -GRAVITY};
    double p[2] = {0.5, y0}, v[2] = {0.0, vy0}, a[2], a_prev[2], F_prev[2] = {0, 0}, F[2] = {0, 0};
    double recent[WINDOW] = {0}, m_a = 0.0, t = 0.0, max_force = 0.0, penetration = 0.0;
    double energy0, work = 0.0, drift = 0.0, drift_max = 0.0;
    long n, n_steps = lround(t_end / h), total_iterations = 0, jumps = 0, nonconverged = 0;
    int status = 0, iterations = 1, kind, i;
    const char *stop = "completed";
    fmi2Component c;

    if (argc < 3) {
        fprintf(stderr, "usage: %s RESOURCES_FOLDER GUID [explicit|added-mass|implicit] [DENSITY] [DX] [T_END] "
                        "[STEP] [Y0] [VY0]\n", argv[0]);
        return 2;
    }
    if (!strcmp(scheme, "explicit")) kind = 0;
    else if (!strcmp(scheme, "added-mass")) kind = 1;
    else if (!strcmp(scheme, "implicit")) kind = 2;
    else {
        fprintf(stderr, "unknown scheme %s: explicit, added-mass or implicit\n", scheme);
        return 2;
    }
    c = plunge_fmu_start("free fall", argv[1], argv[2], fmi2True, t_end, dx, p, v);
    if (!c) return 1;
    a_prev[0] = g[0], a_prev[1] = g[1];
    energy0 = 0.5 * m * (v[0] * v[0] + v[1] * v[1]) + m * GRAVITY * p[1];
    printf("plunge free fall, scheme %s, density %g kg/m3 (m = %.4f kg/m), dx %g m, h %g s\n", scheme, density, m,
           dx, h);
    printf("%8s %10s %10s %12s %14s %10s %5s\n", "t [s]", "y [m]", "vy [m/s]", "penetr. [m]", "force_mean.y",
           "m_a", "iter");
    for (n = 0; n < n_steps; n++) {
        double end_y, end_x, gap, step[2], energy, ma_new = 0.0;
        t = n * h; /* start + n h: no drift from summing */
        for (i = 0; i < 2; i++)
            a[i] = kind == 0 ? F_prev[i] / m + g[i] : (F_prev[i] + m_a * a_prev[i] + m * g[i]) / (m + m_a);
        end_x = p[0] + v[0] * h + 0.5 * a[0] * h * h;
        end_y = p[1] + v[1] * h + 0.5 * a[1] * h * h;
        gap = end_y - RADIUS;
        if (end_x - RADIUS < gap) gap = end_x - RADIUS;
        if (1.0 - end_x - RADIUS < gap) gap = 1.0 - end_x - RADIUS;
        if (gap < 0.5 * dx) {
            stop = "stopped before floor/wall contact";
            break;
        }
        iterations = 1;
        if (kind < 2) {
            CHECK(coupled_step(c, t, h, p, v, a, F, &ma_new));
        } else {
            fmi2FMUstate saved = NULL;
            double omega_start = m / (m + m_a), omega[2], r[2], r_prev[2] = {0, 0}, low[2], high[2], best_a[2] = {0, 0};
            double best = INFINITY, residual = 0.0;
            int k, have_prev = 0;
            CHECK(fmi2GetFMUstate(c, &saved));
            omega[0] = omega[1] = omega_start;
            low[0] = low[1] = -INFINITY;
            high[0] = high[1] = INFINITY;
            for (k = 0; k < MAX_ITERATIONS; k++) {
                double scale;
                int closed = 1;
                CHECK(coupled_step(c, t, h, p, v, a, F, &ma_new));
                for (i = 0; i < 2; i++) r[i] = F[i] / m + g[i] - a[i];
                scale = norm(a) > GRAVITY ? norm(a) : GRAVITY;
                residual = norm(r) / scale;
                iterations = k + 1;
                if (residual < best) best = residual, best_a[0] = a[0], best_a[1] = a[1];
                if (residual <= RTOL) break;
                for (i = 0; i < 2; i++) {
                    if (r[i] > 0 && a[i] > low[i]) low[i] = a[i];
                    if (r[i] <= 0 && a[i] < high[i]) high[i] = a[i];
                    if (!(fabs(r[i]) <= RTOL * scale || high[i] - low[i] <= RTOL * scale)) closed = 0;
                }
                if (closed) {
                    /* The force jumps inside the bracket: no acceleration satisfies Newton's law. The
                     * body follows the force the fluid gave (exactly that impulse and that work). */
                    jumps++;
                    for (i = 0; i < 2; i++) a[i] = F[i] / m + g[i];
                    break;
                }
                if (k == MAX_ITERATIONS - 1) {
                    /* Not converged: redo the step with the iterate of the smallest residual. */
                    nonconverged++;
                    CHECK(fmi2SetFMUstate(c, saved));
                    a[0] = best_a[0], a[1] = best_a[1];
                    CHECK(coupled_step(c, t, h, p, v, a, F, &ma_new));
                    break;
                }
                for (i = 0; i < 2; i++) {
                    double d = r[i] - r_prev[i], proposal;
                    if (have_prev && d != 0.0) omega[i] = -omega[i] * r_prev[i] / d;
                    if (!(omega[i] > 0.0 && omega[i] <= 1.0)) omega[i] = omega_start;
                    proposal = a[i] + omega[i] * r[i];
                    if ((proposal <= low[i] || proposal >= high[i]) && isfinite(low[i]) && isfinite(high[i]))
                        proposal = 0.5 * (low[i] + high[i]);
                    r_prev[i] = r[i];
                    a[i] = proposal;
                }
                have_prev = 1;
                CHECK(fmi2SetFMUstate(c, saved));
            }
            CHECK(fmi2FreeFMUstate(c, &saved));
        }
        total_iterations += iterations;
        for (i = 0; i < 2; i++) {
            step[i] = v[i] * h + 0.5 * a[i] * h * h;
            p[i] += step[i];
            v[i] += a[i] * h;
        }
        work += F[0] * step[0] + F[1] * step[1];
        energy = 0.5 * m * (v[0] * v[0] + v[1] * v[1]) + m * GRAVITY * p[1];
        drift = energy - energy0 - work;
        if (fabs(drift) > drift_max) drift_max = fabs(drift);
        /* m_a for the next step: 1.5 x the largest estimate of the last WINDOW steps. */
        recent[n % WINDOW] = ma_new;
        m_a = 0.0;
        for (i = 0; i < WINDOW; i++)
            if (recent[i] > m_a) m_a = recent[i];
        m_a *= 1.5;
        for (i = 0; i < 2; i++) F_prev[i] = F[i], a_prev[i] = a[i];
        if (fabs(F[1]) > max_force) max_force = fabs(F[1]);
        penetration = 0.3 - (p[1] - RADIUS);
        if (!isfinite(p[0] + p[1] + v[0] + v[1] + F[0] + F[1]) || norm(v) > 5.0 * (sqrt(2 * GRAVITY * y0) + fabs(vy0) + 1)) {
            stop = "diverged";
            status = 1;
            t = (n + 1) * h;
            break;
        }
        t = (n + 1) * h;
        if ((n + 1) % 10 == 0 || n + 1 == n_steps)
            printf("%8.4f %10.5f %10.4f %12.5f %14.3f %10.3f %5d\n", t, p[1], v[1], penetration, F[1], ma_new,
                   iterations);
    }
    printf("%s at t = %.4f s: max |force_mean.y| %.3f N/m, energy drift max %.4g J/m, iterations %ld, "
           "on a jump %ld, not converged %ld\n", stop, t, max_force, drift_max, total_iterations, jumps, nonconverged);
    CHECK(fmi2Terminate(c));
done:
    fmi2FreeInstance(c);
    return status;
}
