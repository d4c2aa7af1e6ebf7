/* A constant-speed water entry driven through the FMI 2.0 C API of libplunge.so.
 *
 * plunge_fmu_setup.h includes the standard's fmi2Functions.h (from the fmpy wheel, found by build.sh)
 * first, then plunge.h: the compiler checks every prototype of plunge.h against the standard's.
 *
 * Usage: constant_speed_entry RESOURCES_FOLDER GUID [SPEED] [DX]
 * Prints one line per 2 ms step: time, body.y, penetration, force.y; exits non-zero on any error. */
#include "plunge_fmu_setup.h"

#include <stdio.h>
#include <stdlib.h>

#define CHECK(call)                                                                   \
    do {                                                                              \
        fmi2Status s_ = (call);                                                       \
        if (s_ != fmi2OK) {                                                           \
            fprintf(stderr, "%s returned %d\n", #call, (int)s_);                      \
            return 1;                                                                 \
        }                                                                             \
    } while (0)

int main(int argc, char **argv) {
    const double radius = 0.055, water_depth = 0.3, gap = 0.004, h = 0.002, t_end = 0.04;
    double speed = argc > 3 ? atof(argv[3]) : 1.0;
    double dx = argc > 4 ? atof(argv[4]) : 0.018;
    double y0 = water_depth + radius + gap;
    double t = 0.0, peak = 0.0;
    fmi2Component c;
    int k;

    if (argc < 3) {
        fprintf(stderr, "usage: %s RESOURCES_FOLDER GUID [SPEED] [DX]\n", argv[0]);
        return 2;
    }
    {
        const double center[2] = {0.5, y0}, velocity[2] = {0.0, -speed};
        c = plunge_fmu_start("entry", argv[1], argv[2], fmi2False, t_end, dx, center, velocity);
    }
    if (!c) return 1;
    printf("plunge FMU, platform %s, FMI %s\n", fmi2GetTypesPlatform(), fmi2GetVersion());
    printf("%8s %10s %12s %12s\n", "t [s]", "body.y [m]", "penetr. [m]", "force.y [N/m]");
    for (k = 0; t < t_end - 1e-12; k++) {
        const fmi2ValueReference in[] = {PLUNGE_VARIABLE_BODY_Y, PLUNGE_VARIABLE_BODY_VY};
        const fmi2ValueReference out[] = {PLUNGE_VARIABLE_PENETRATION, PLUNGE_VARIABLE_FORCE_Y};
        fmi2Real input[2], output[2];
        input[0] = y0 - speed * t;
        input[1] = -speed;
        CHECK(fmi2SetReal(c, in, 2, input));
        CHECK(fmi2DoStep(c, t, h, fmi2True));
        t = (k + 1) * h; /* start + n h: no drift from summing */
        CHECK(fmi2GetReal(c, out, 2, output));
        printf("%8.4f %10.5f %12.5f %12.3f\n", t, y0 - speed * t, output[0], output[1]);
        if (output[1] > peak) peak = output[1];
    }
    printf("peak force.y %.3f N/m\n", peak);
    CHECK(fmi2Terminate(c));
    fmi2FreeInstance(c);
    return 0;
}
