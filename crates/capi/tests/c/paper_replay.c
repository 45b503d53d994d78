/*
 * Replays a recorded run through the C ABI and checks the commands bit for bit.
 *
 * usage: paper_replay DATA [SCENARIO_TOML]
 *
 * DATA (written by tests/c_program.rs from a Rust run of the paper scenario) is text:
 *   line 1: "auvdive-replay 1 ROWS DIAG"
 *   then ROWS lines of whitespace-separated fields; doubles are the 16 hex digits of their
 *   IEEE-754 bits, so nothing is lost in decimal conversion:
 *     t eta[6] nu[6] z_d[4] psi_d n_d dt    (20 inputs)
 *     delta_s delta_r n                     (the Rust run's command)
 *     health                                (decimal integer)
 *     diag[DIAG]                            (the Rust run's diagnostics)
 *
 * The controller is created twice, from the default gains struct (the paper scenario's
 * controller: eq. 43, paper mode, paper-69 basis) and, if SCENARIO_TOML is given, from that
 * file's [controller] table; both are stepped over every row and compared exactly.
 * Exit status: 0 all equal, 1 a mismatch, 2 bad usage, input or ABI error.
 */
#include "auvdive.h"

#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define N_INPUTS 20

static double from_bits(uint64_t b) {
    double d;
    memcpy(&d, &b, sizeof d);
    return d;
}

static uint64_t to_bits(double d) {
    uint64_t b;
    memcpy(&b, &d, sizeof b);
    return b;
}

static int read_hex(FILE *f, double *out) {
    char buf[32];
    if (fscanf(f, "%31s", buf) != 1) {
        return 0;
    }
    char *end = NULL;
    unsigned long long v = strtoull(buf, &end, 16);
    if (end == buf || *end != '\0') {
        return 0;
    }
    *out = from_bits((uint64_t)v);
    return 1;
}

static char *read_file(const char *path) {
    FILE *f = fopen(path, "rb");
    if (!f) {
        return NULL;
    }
    if (fseek(f, 0, SEEK_END) != 0) {
        fclose(f);
        return NULL;
    }
    long n = ftell(f);
    if (n < 0 || fseek(f, 0, SEEK_SET) != 0) {
        fclose(f);
        return NULL;
    }
    char *text = malloc((size_t)n + 1);
    if (text && fread(text, 1, (size_t)n, f) != (size_t)n) {
        free(text);
        text = NULL;
    }
    if (text) {
        text[n] = '\0';
    }
    fclose(f);
    return text;
}

typedef struct {
    const char *name;
    AuvdiveController *ctrl;
    long mismatches;
} Replay;

/* Compare one value; print the first few mismatches with both values in %a. */
static void check(Replay *r, long row, const char *what, double got, double want) {
    if (to_bits(got) != to_bits(want)) {
        if (r->mismatches < 5) {
            printf("%s: row %ld %s: C %a (0x%016" PRIx64 ") != Rust %a (0x%016" PRIx64 ")\n",
                   r->name, row, what, got, to_bits(got), want, to_bits(want));
        }
        r->mismatches++;
    }
}

int main(int argc, char **argv) {
    if (argc < 2 || argc > 3) {
        fprintf(stderr, "usage: %s DATA [SCENARIO_TOML]\n", argv[0]);
        return 2;
    }
    if (auvdive_abi_version() != AUVDIVE_ABI_VERSION) {
        fprintf(stderr, "ABI mismatch: header %d, library %u\n", AUVDIVE_ABI_VERSION,
                auvdive_abi_version());
        return 2;
    }
    printf("libauvdive_capi %s, ABI %u\n", auvdive_version(), auvdive_abi_version());

    FILE *f = fopen(argv[1], "r");
    if (!f) {
        perror(argv[1]);
        return 2;
    }
    long rows = 0;
    int n_diag = 0;
    if (fscanf(f, "auvdive-replay 1 %ld %d", &rows, &n_diag) != 2 || rows <= 0 || n_diag < 0 ||
        n_diag > AUVDIVE_MAX_DIAGNOSTICS) {
        fprintf(stderr, "%s: bad header\n", argv[1]);
        fclose(f);
        return 2;
    }

    Replay replays[2];
    int n_replays = 0;
    AuvdiveError err;

    AuvdiveNnBacksteppingGains gains;
    AuvdiveNnBacksteppingOptions options;
    if (auvdive_nn_backstepping_gains_default(&gains) != AUVDIVE_OK ||
        auvdive_nn_backstepping_options_default(&options) != AUVDIVE_OK) {
        fprintf(stderr, "defaults failed\n");
        fclose(f);
        return 2;
    }
    replays[n_replays] = (Replay){"struct", NULL, 0};
    if (auvdive_nn_backstepping_create(&gains, &options, &replays[n_replays].ctrl, &err) !=
        AUVDIVE_OK) {
        fprintf(stderr, "create failed: %s (%s)\n", err.message, err.field);
        fclose(f);
        return 2;
    }
    n_replays++;

    if (argc == 3) {
        char *text = read_file(argv[2]);
        if (!text) {
            perror(argv[2]);
            fclose(f);
            return 2;
        }
        replays[n_replays] = (Replay){"toml", NULL, 0};
        int rc = auvdive_create_from_toml(text, &replays[n_replays].ctrl, &err);
        free(text);
        if (rc != AUVDIVE_OK) {
            fprintf(stderr, "create_from_toml failed (%d): %s\n", rc, err.message);
            fclose(f);
            return 2;
        }
        n_replays++;
    }

    for (int k = 0; k < n_replays; k++) {
        int n = auvdive_diagnostic_count(replays[k].ctrl);
        if (n != n_diag) {
            fprintf(stderr, "%s: %d diagnostics, the data has %d\n", replays[k].name, n, n_diag);
            fclose(f);
            return 2;
        }
    }

    long row = 0;
    for (; row < rows; row++) {
        double in[N_INPUTS];
        double want_cmd[3];
        double want_diag[AUVDIVE_MAX_DIAGNOSTICS];
        int want_health = -100;
        int ok = 1;
        for (int i = 0; i < N_INPUTS && ok; i++) {
            ok = read_hex(f, &in[i]);
        }
        for (int i = 0; i < 3 && ok; i++) {
            ok = read_hex(f, &want_cmd[i]);
        }
        ok = ok && fscanf(f, "%d", &want_health) == 1;
        for (int i = 0; i < n_diag && ok; i++) {
            ok = read_hex(f, &want_diag[i]);
        }
        if (!ok) {
            fprintf(stderr, "%s: row %ld is malformed\n", argv[1], row);
            fclose(f);
            return 2;
        }
        AuvdiveMeasurement m;
        AuvdiveReference ref;
        m.t = in[0];
        memcpy(m.eta, &in[1], sizeof m.eta);
        memcpy(m.nu, &in[7], sizeof m.nu);
        memcpy(ref.z_d, &in[13], sizeof ref.z_d);
        ref.psi_d = in[17];
        ref.n_d = in[18];
        double dt = in[19];

        for (int k = 0; k < n_replays; k++) {
            Replay *r = &replays[k];
            AuvdiveCommand cmd;
            AuvdiveDiagnostics diag;
            int health = auvdive_step(r->ctrl, &m, &ref, dt, &cmd, &diag);
            if (health < 0) {
                fprintf(stderr, "%s: step failed with %d\n", r->name, health);
                fclose(f);
                return 2;
            }
            check(r, row, "delta_s", cmd.delta_s, want_cmd[0]);
            check(r, row, "delta_r", cmd.delta_r, want_cmd[1]);
            check(r, row, "n", cmd.n, want_cmd[2]);
            check(r, row, "health", (double)health, (double)want_health);
            for (int i = 0; i < n_diag; i++) {
                char name[64];
                if (auvdive_diagnostic_name(r->ctrl, (uint32_t)i, name, sizeof name) < 0) {
                    strcpy(name, "?");
                }
                char what[80];
                snprintf(what, sizeof what, "diag %s", name);
                check(r, row, what, diag.values[i], want_diag[i]);
            }
            if (row == rows - 1) {
                printf("%s: last row t = %a s: delta_s = %a rad (0x%016" PRIx64 ")\n", r->name,
                       m.t, cmd.delta_s, to_bits(cmd.delta_s));
            }
        }
    }
    fclose(f);

    long total = 0;
    for (int k = 0; k < n_replays; k++) {
        printf("%s: %ld rows compared, %ld mismatches\n", replays[k].name, row,
               replays[k].mismatches);
        total += replays[k].mismatches;
        auvdive_destroy(replays[k].ctrl);
    }
    return total == 0 ? 0 : 1;
}
