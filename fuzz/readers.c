/* readers.c -- see readers.h. */
#include "fuzz/readers.h"

#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "advise/advise.h"
#include "analysis/crack_speed.h"
#include "analysis/marker_metrics.h"
#include "analysis/marker_rows.h"
#include "core/params.h"
#include "io/atomic.h"
#include "io/caaml.h"
#include "io/jsonio.h"
#include "run/checkpoint.h"
#include "run/record.h"
#include "run/run.h"
#include "scene/scene.h"
#include "sweep/sweep.h"

const char *const FUZZ_READERS[] = { "scene", "sweep", "markers", "caaml", "json", "checkpoint", NULL };

static int refused(const char *err)
{
    fprintf(stderr, "refused: %s\n", err);
    return 1;
}

/* The repository (for the sweep's base scene, the checkpoint's streams):
 * $FUZZ_ROOT, else the working directory. */
static const char *root(void)
{
    const char *r = getenv("FUZZ_ROOT");
    return r && r[0] ? r : ".";
}

static int fuzz_scene(const char *path)
{
    static Params p;
    char err[2048];
    params_defaults(&p);
    if (params_read_file(&p, path, err, sizeof err) || params_check(&p, err, sizeof err)) return refused(err);
    return 0;
}

static int fuzz_sweep(const char *path)
{
    static Sweep s;
    char err[2048];
    if (sweep_parse(&s, path, root(), err, sizeof err)) return refused(err);
    for (int quick = 0; quick < 2; quick++) {
        SweepPlan plan;
        memset(&plan, 0, sizeof plan);
        const int bad = sweep_expand(&s, quick, &plan, err, sizeof err);
        sweep_plan_free(&plan);
        if (bad) return refused(err);
    }
    return 0;
}

/* What pst speed does with the tracks (src/main.c), and the markers' metrics. */
static int fuzz_markers(const char *path)
{
    char err[1024];
    MarkerRows *m = rows_from_csv(path, err, sizeof err);
    if (!m) return refused(err);
    const double hc = marker_collapse_height(m);
    double thr[CS_MAX_THRESHOLDS];
    const int n_thr = crack_auto_thresholds(m, thr);
    CrackSpeed cs;
    memset(&cs, 0, sizeof cs);
    if (n_thr > 0) (void)crack_speed(m, thr, n_thr, &cs, err, sizeof err);
    (void)marker_rebound(m, hc);
    rows_free(m);
    return 0;
}

/* The profile, the slab's density above every failure layer, and the
 * questions pst advise --caaml asks (the slope given where the file has none). */
static int fuzz_caaml(const char *path)
{
    char err[2048];
    CaamlProfile p;
    if (caaml_read(path, &p, err, sizeof err)) return refused(err);
    for (int k = 0; k < p.n_pst; k++) {
        double rho;
        if (p.pst[k].failed) (void)caaml_slab_density(&p, p.pst[k].depth_top_m, NAN, &rho, err, sizeof err);
    }
    caaml_free(&p);
    AdviseCase *cases = NULL;
    int n = 0;
    const int bad = advise_cases_from_caaml(path, 0, 200.0, 20.0, &cases, &n, err, sizeof err);
    free(cases);
    return bad ? refused(err) : 0;
}

/* A run record as pst sweep --gather and pst advise --simulate read it. */
static int fuzz_json(const char *path)
{
    static const char *const numbers[] = { "analysis.critical_length_m", "analysis.propagation_distance_m",
                                           "analysis.arrest_distance_m", "analysis.crack_speed_wl_front_mps",
                                           "analysis.crack_speed_mps", "analysis.sigma_xx_max_pa" };
    char err[1024], outcome[16];
    json_t *doc = record_read_summary(path, err, sizeof err);
    if (!doc) return refused(err);
    int bad = ji_string(doc, "analysis.outcome", outcome, sizeof outcome, path, err, sizeof err);
    for (size_t k = 0; !bad && k < sizeof numbers / sizeof numbers[0]; k++) {
        double x;
        bad = ji_number(doc, numbers[k], 1, &x, path, err, sizeof err);
    }
    json_decref(doc);
    return bad ? refused(err) : 0;
}

/* ---- checkpoints ------------------------------------------------------------------ */

static unsigned char *read_all(const char *path, size_t *n)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    size_t cap = 1 << 16;
    unsigned char *d = malloc(cap);
    *n = 0;
    for (size_t got; d && (got = fread(d + *n, 1, cap - *n, f)) > 0;) {
        *n += got;
        if (*n == cap) d = realloc(d, cap *= 2);
    }
    fclose(f);
    return d;
}

static int write_all(const char *path, const unsigned char *d, size_t n)
{
    FILE *f = fopen(path, "wb");
    if (!f) return 1;
    const int bad = (n && fwrite(d, 1, n, f) != n) | fclose(f);
    return bad;
}

/* The run directory of one input: the seeds' streamed files, and the image. */
static int make_run_dir(char *dir, size_t n, const unsigned char *img, size_t len)
{
    static const char *const streams[] = { "timeseries.csv", "markers.csv", "analysis.csv" };
    const char *tmp = getenv("TMPDIR");
    snprintf(dir, n, "%s/snowdem-fuzz-XXXXXX", tmp && tmp[0] ? tmp : "/tmp");
    if (!mkdtemp(dir)) return 1;
    const char *data = getenv("FUZZ_CHECKPOINT_DATA");
    char from[8300], to[4200], def[4096];
    snprintf(def, sizeof def, "%s/fuzz/data/checkpoint", root());
    for (size_t k = 0; k < sizeof streams / sizeof streams[0]; k++) {
        size_t got;
        snprintf(from, sizeof from, "%s/%s", data && data[0] ? data : def, streams[k]);
        unsigned char *d = read_all(from, &got);
        snprintf(to, sizeof to, "%s/%s", dir, streams[k]);
        if (d) write_all(to, d, got);
        free(d);
    }
    snprintf(to, sizeof to, "%s/%s", dir, CHECKPOINT_FILE);
    return write_all(to, img, len);
}

/* The run directory and the files the resume wrote in it (no subdirectories). */
static void remove_run_dir(const char *dir)
{
    DIR *d = opendir(dir);
    char path[4400];
    for (struct dirent *e; d && (e = readdir(d)) != NULL;) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        unlink(path);
    }
    if (d) closedir(d);
    rmdir(dir);
}

/* What pst resume does (src/main.c), then at most a few steps of the run. */
static int resume_in(const char *dir)
{
    static Sim sim;
    static RunStreams st;
    memset(&sim, 0, sizeof sim);
    memset(&st, 0, sizeof st);
    char err[4200];
    Checkpoint ck;
    if (checkpoint_load(dir, &ck, err, sizeof err) || checkpoint_params(&ck, &sim.p, err, sizeof err)) {
        checkpoint_free(&ck);
        return refused(err);
    }
    TimestepReport tr;
    int bad = run_prepare(&sim, &tr, err, sizeof err);
    if (!bad) bad = checkpoint_restore(&ck, &sim, &st, dir, err, sizeof err);
    checkpoint_free(&ck);
    if (bad) {
        sim_free(&sim);
        return refused(err);
    }
    sim.p.run_t_end = fmin(sim.p.run_t_end, sim.t + 3.5 * sim.dt); /* a few steps: the restored state used */
    sim.p.output_plots = 0;
    RunOptions opt = { st.scene, dir, 0, 0.0 };
    const int status = run_resume(&sim, &tr, &opt, &st);
    sim_free(&sim);
    return status == 0 ? 0 : 1;
}

static int fuzz_checkpoint(const char *path)
{
    size_t n;
    unsigned char *d = read_all(path, &n);
    if (!d || n < 1) {
        free(d);
        return refused("no mode byte");
    }
    const int mode = d[0];
    unsigned char *img = d + 1;
    const size_t len = n - 1;
    checkpoint_image_seal(img, len, CK_SEAL_BINARY | (mode & 1 ? CK_SEAL_CHECKSUM : 0) | (mode & 2 ? CK_SEAL_LENGTH : 0));
    char dir[4096];
    int status = make_run_dir(dir, sizeof dir, img, len);
    free(d);
    if (status) return refused("cannot make a run directory");
    status = resume_in(dir);
    remove_run_dir(dir);
    return status;
}

int fuzz_reader(const char *name, const char *path)
{
    if (!strcmp(name, "scene")) return fuzz_scene(path);
    if (!strcmp(name, "sweep")) return fuzz_sweep(path);
    if (!strcmp(name, "markers")) return fuzz_markers(path);
    if (!strcmp(name, "caaml")) return fuzz_caaml(path);
    if (!strcmp(name, "json")) return fuzz_json(path);
    if (!strcmp(name, "checkpoint")) return fuzz_checkpoint(path);
    return -1;
}
