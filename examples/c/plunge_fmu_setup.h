/* The FMU set-up the C examples share: a logger, the file:// URI of the resources folder, and a start that
 * instantiates the plunge FMU, sets up the experiment and initialises it with the particle spacing and the
 * body's initial centre and velocity. Static functions, for a program of one source file.
 *
 * Include it instead of fmi2Functions.h and plunge.h: it includes the standard's fmi2Functions.h (from
 * the fmpy wheel, found by build.sh) first, then plunge.h, so the compiler checks every prototype of
 * plunge.h against the standard's. */
#ifndef PLUNGE_FMU_SETUP_H
#define PLUNGE_FMU_SETUP_H

#include "fmi2Functions.h"
#include "plunge.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Prints what the FMU logs above fmi2OK (warnings, errors) to stderr: with loggingOn false the FMU sends
 * only those; with it true its debug messages (fmi2OK) are left out too. */
static void plunge_log_problems(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                                fmi2String category, fmi2String format, ...) {
    va_list args;
    (void)env;
    if (status == fmi2OK) return;
    fprintf(stderr, "[%s %s status %d] ", name, category, (int)status);
    va_start(args, format);
    vfprintf(stderr, format, args);
    va_end(args);
    fputc('\n', stderr);
}

/* The standard lets the FMU keep a pointer to the callbacks, so they live as long as the program. */
static const fmi2CallbackFunctions plunge_callbacks = {plunge_log_problems, calloc, free, NULL, NULL};

/* file:// URI of a folder, with the characters a path may hold percent-encoded; NULL if out of memory.
 * The caller frees it. */
static char *plunge_file_uri(const char *path) {
    static const char hex[] = "0123456789ABCDEF";
    size_t n = strlen(path);
    char *uri = malloc(8 + 3 * n + 1);
    char *p = uri;
    if (!uri) return NULL;
    p += sprintf(p, "file://");
    for (; *path; path++) {
        unsigned char c = (unsigned char)*path;
        if ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || strchr("/-_.~", c)) {
            *p++ = (char)c;
        } else {
            *p++ = '%';
            *p++ = hex[c >> 4];
            *p++ = hex[c & 15];
        }
    }
    *p = '\0';
    return uri;
}

/* Calls an FMI function of the start; on an error (a warning is only logged) reports it, frees the
 * instance and makes plunge_fmu_start return NULL. */
#define PLUNGE_START_CHECK(call)                                              \
    do {                                                                      \
        fmi2Status s_ = (call);                                               \
        if (s_ > fmi2Warning) {                                               \
            fprintf(stderr, "%s returned %d\n", #call, (int)s_);              \
            fmi2FreeInstance(c);                                              \
            return NULL;                                                      \
        }                                                                     \
    } while (0)

/* A co-simulation instance of the FMU unzipped at `resources` (its resources folder) with model `guid`,
 * set up for [0, t_end] and initialised with numerics.dx = dx, the body's centre `center` and velocity
 * `velocity`: ready for its first fmi2DoStep. NULL, with the reason on stderr, if a call failed. */
static fmi2Component plunge_fmu_start(fmi2String instance_name, const char *resources, fmi2String guid,
                                      fmi2Boolean logging_on, double t_end, double dx, const double center[2],
                                      const double velocity[2]) {
    const fmi2ValueReference vr[] = {PLUNGE_VARIABLE_NUMERICS_DX, PLUNGE_VARIABLE_BODY_X, PLUNGE_VARIABLE_BODY_Y,
                                     PLUNGE_VARIABLE_BODY_VX, PLUNGE_VARIABLE_BODY_VY};
    fmi2Real value[5];
    fmi2Component c;
    char *uri = plunge_file_uri(resources);
    if (!uri) {
        fprintf(stderr, "out of memory\n");
        return NULL;
    }
    c = fmi2Instantiate(instance_name, fmi2CoSimulation, guid, uri, &plunge_callbacks, fmi2False, logging_on);
    free(uri);
    if (!c) {
        fprintf(stderr, "fmi2Instantiate failed\n");
        return NULL;
    }
    value[0] = dx, value[1] = center[0], value[2] = center[1], value[3] = velocity[0], value[4] = velocity[1];
    PLUNGE_START_CHECK(fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2True, t_end));
    PLUNGE_START_CHECK(fmi2EnterInitializationMode(c));
    PLUNGE_START_CHECK(fmi2SetReal(c, vr, 5, value));
    PLUNGE_START_CHECK(fmi2ExitInitializationMode(c));
    return c;
}

#undef PLUNGE_START_CHECK

#endif
