/* test_checkpoint.c -- exact checkpoint and restart (src/run/checkpoint.c).
 *
 * Covers:
 *   - every member of every struct the checkpoint walks (Sim, Grains, Bonds,
 *     Contacts, Saw, RunStreams, Insitu, Series, Points) is in its table:
 *     the listed members tile the struct (a new member that is not listed
 *     leaves a gap and fails here, naming the struct and the bytes);
 *   - bin/pst run --checkpoint-every stopped after its first checkpoint and
 *     `pst resume`d: every output file (summary.json less wall times,
 *     markers.csv, timeseries.csv, breaks.csv, analysis.csv, the VTK dumps
 *     and their .pvd, snapshots, stress maps, crack files) byte-identical to
 *     an uninterrupted run's, and the final states equal field by field
 *     (both runs keep a final checkpoint: SNOWDEM_KEEP_FINAL_CHECKPOINT);
 *     stopped by SIGKILL, by SIGINT and by SIGTERM (a batch system's
 *     pre-emption: exit 130 and a checkpoint at the stop, as for Ctrl-C);
 *   - the same with 2 threads on a scene large enough to use them (L = 7 m),
 *     SNOWDEM_TEAM=fixed so that every step runs on both (asserted from the
 *     runs' "team" records), and a 1-thread run resumed with 2 threads;
 *   - a finished run deletes its checkpoint, and `pst resume` of it, or of
 *     a checkpoint kept at the end, is refused;
 *   - refused with exit 2 and a message, within 1 s of CPU and 100 MB, and
 *     with the run directory left as it was: no checkpoint, a truncated, a
 *     corrupted, an empty one, one with trailing bytes, another format
 *     version, another parameter size, a payload length that does not match
 *     the file (4.6e18, and one whose sum wraps), one written by another
 *     build of pst, outputs edited since the checkpoint, and the edits of
 *     issue 21 with a recomputed checksum (a checksum is not validation):
 *     indices outside the scene, unterminated strings, a stream offset of
 *     -2, counts negative or beyond the file, dt 0 or negative, t NaN, step
 *     -1, a bond kind of 32, a stream named "/../victim.txt" (the file
 *     outside the run directory stays untouched), parameters out of range,
 *     grains that are not the scene's.
 *
 * The stops are deterministic: with SNOWDEM_STOP_AT_CHECKPOINT=1 the run
 * stops itself (SIGSTOP) once its first checkpoint is on disk, the test
 * sends the signal and continues it (no race with a 0.4 s run).
 */
#include "testutil.h"

#include "core/params.h"
#include "io/jsonio.h"
#include "run/checkpoint.h"

#include <dirent.h>
#include <math.h>
#include <signal.h>
#include <stdint.h>
#include <sys/stat.h>
#include <unistd.h>

#define PATH_LEN 4096
#include "fsutil.h"
#include "child.h"

static char g_root[PATH_LEN - 128], g_pst[PATH_LEN], g_scene[PATH_LEN];
static char *g_dir;

/* A short PST whose saw reaches the weak layer early: bonds break and
 * contacts change after the checkpoints; VTK dumps and snapshots before and
 * after them. */
#define RUN_SETS                                                                                           \
    "--set", "run.settle_time=0.01", "--set", "run.t_end=0.05", "--set", "run.dt_factor=0.5", "--set",       \
        "saw.start_x=-0.01", "--set",                                                                        \
        "saw.speed=5", "--set", "output.plots=off", "--set", "output.vtk_times=0.005,0.02", "--set",        \
        "output.vtk_interval=0.02", "--set", "output.snapshot_times=0.005,0.02", "--quiet"

/* The refusals' bounds (issue 21): CPU time and peak memory of pst resume. */
#define REFUSAL_CPU_S 1.0
#define REFUSAL_RSS_KB (TU_MEMORY_SCALE * 100L * 1024L)

/* ---- layouts ------------------------------------------------------------------- */

static void test_every_member_listed(void **state)
{
    (void)state;
    static CheckpointLayout l[16];
    const int n = checkpoint_layouts(l, 16);
    assert_true(n >= 9);
    for (int k = 0; k < n; k++) {
        /* members in offset order, then no gap wider than alignment padding */
        CheckpointMember *m = l[k].member;
        for (int a = 1; a < l[k].n; a++)
            for (int z = a; z > 0 && m[z - 1].offset > m[z].offset; z--) {
                CheckpointMember t = m[z];
                m[z] = m[z - 1];
                m[z - 1] = t;
            }
        size_t end = 0;
        for (int q = 0; q < l[k].n; q++) {
            const size_t align = m[q].size < 8 ? m[q].size : 8;
            if (m[q].offset < end || m[q].offset - end >= align) {
                print_error("%s: bytes %zu .. %zu are not in the checkpoint table (before %s): a new member? list it "
                            "in src/run/checkpoint.c (saved, or rebuilt and by what)\n",
                            l[k].name, end, m[q].offset, m[q].name);
                fail();
            }
            end = m[q].offset + m[q].size;
        }
        if (l[k].size - end >= 8) {
            print_error("%s: its last %zu bytes are not in the checkpoint table\n", l[k].name, l[k].size - end);
            fail();
        }
    }
}

/* ---- runs ---------------------------------------------------------------------- */

static void set_keep(int on)
{
    if (on) setenv("SNOWDEM_KEEP_FINAL_CHECKPOINT", "1", 1);
    else unsetenv("SNOWDEM_KEEP_FINAL_CHECKPOINT");
}

static Result run_ok(const char *const *args, const char *what)
{
    Result r = run_child(g_pst, args, g_dir, 300.0, what);
    if (r.status != 0) print_error("%s: status %d: %s\n", what, r.status, r.err);
    assert_int_equal(r.status, 0);
    return r;
}

/* Starts `pst run` with checkpoints; once it has stopped itself after its
 * first checkpoint (SNOWDEM_STOP_AT_CHECKPOINT), sends sig and continues
 * it; returns its exit status. */
static int run_and_stop(const char *const *args, int sig)
{
    char o[PATH_LEN + 16], e[PATH_LEN + 16];
    snprintf(o, sizeof o, "%s/stop.out", g_dir);
    snprintf(e, sizeof e, "%s/stop.err", g_dir);
    setenv("SNOWDEM_STOP_AT_CHECKPOINT", "1", 1);
    pid_t pid = spawn_child(g_pst, args, o, e);
    unsetenv("SNOWDEM_STOP_AT_CHECKPOINT");
    int w;
    const pid_t got = waitpid(pid, &w, WUNTRACED);
    assert_int_equal(got, pid);
    if (!WIFSTOPPED(w)) {
        char *text = slurp_file(e);
        print_error("the run ended (status %d) before its first checkpoint: %s\n", decode_status(w), text ? text : "");
        free(text);
        fail();
    }
    kill(pid, sig);
    kill(pid, SIGCONT);
    const int status = wait_child(pid, 300.0, "the stopped run");
    unlink(o);
    unlink(e);
    return status;
}

/* summary.json of dir without its wall times (they may differ), and
 * without what the team did (team sizes follow the measured wall time). */
static json_t *summary_less_wall(const char *dir)
{
    char path[PATH_LEN + 32], err[1024];
    snprintf(path, sizeof path, "%s/summary.json", dir);
    json_t *doc = ji_load(path, err, sizeof err);
    if (!doc) fail_msg("%s", err);
    static const char *const wall[] = { "wall_time_s", "settle_wall_time_s", "particle_steps_per_second", "timers_s", "team" };
    for (size_t k = 0; k < sizeof wall / sizeof wall[0]; k++) assert_int_equal(json_object_del(doc, wall[k]), 0);
    return doc;
}

/* The run of dir ran every step of its last segment on two threads. */
static void assert_two_threads(const char *dir)
{
    char path[PATH_LEN + 32], err[1024];
    snprintf(path, sizeof path, "%s/summary.json", dir);
    json_t *doc = ji_load(path, err, sizeof err);
    if (!doc) fail_msg("%s", err);
    double steps, multi;
    assert_int_equal(ji_number(doc, "team.steps", 0, &steps, path, err, sizeof err), 0);
    assert_int_equal(ji_number(doc, "team.steps_multi", 0, &multi, path, err, sizeof err), 0);
    print_message("    %s: %.0f of %.0f steps on two threads\n", dir, multi, steps);
    assert_true(steps > 0 && multi == steps);
    json_decref(doc);
}

/* Every file of a in b, byte-identical (summary.json less wall times), and
 * the final states equal field by field. */
static void assert_same_run(const char *a, const char *b)
{
    DIR *d = opendir(a);
    assert_non_null(d);
    struct dirent *e;
    int files = 0;
    while ((e = readdir(d)) != NULL) {
        if (e->d_name[0] == '.' || !strcmp(e->d_name, "checkpoint.bin")) continue;
        char pa[PATH_LEN + 300], pb[PATH_LEN + 300];
        snprintf(pa, sizeof pa, "%s/%s", a, e->d_name);
        snprintf(pb, sizeof pb, "%s/%s", b, e->d_name);
        files++;
        if (!strcmp(e->d_name, "summary.json")) {
            json_t *ja = summary_less_wall(a), *jb = summary_less_wall(b);
            if (!json_equal(ja, jb)) fail_msg("summary.json differs (less wall times): %s", e->d_name);
            json_decref(ja);
            json_decref(jb);
            continue;
        }
        char *ta = slurp_file(pa), *tb = slurp_file(pb);
        if (!tb) fail_msg("%s is missing after the resume", pb);
        if (strcmp(ta, tb)) fail_msg("%s differs after the resume", e->d_name);
        free(ta);
        free(tb);
    }
    closedir(d);
    assert_true(files >= 15);
    char diff[512];
    /* wall times, and when the runs took checkpoints (not part of the simulated state) */
    static const char *const skip[] = { "sim.timer", "run.settle_wall", "run.wall_before", "run.checkpoint_every",
                                        "run.next_checkpoint", NULL };
    const int st = checkpoint_compare(a, b, skip, diff, sizeof diff);
    if (st) fail_msg("final states differ: %s", diff);
}

/* The uninterrupted run (ref, made once per length) against one stopped by
 * sig and resumed; threads of the stopped run and of the resume. */
static void kill_resume(const char *name, int sig, const char *threads, const char *resume_threads, const char *length,
                        const char *t_end)
{
    char ref[PATH_LEN], run[PATH_LEN], ref_summary[PATH_LEN + 32];
    snprintf(ref, sizeof ref, "%s/ref-%s-%s", g_dir, length, t_end);
    snprintf(run, sizeof run, "%s/%s-run", g_dir, name);
    snprintf(ref_summary, sizeof ref_summary, "%s/summary.json", ref);
    set_keep(1);
    if (!exists(ref_summary)) {
        Result r = run_ok(ARGS("run", g_scene, "--out", ref, "--threads", threads, RUN_SETS, "--set", length, "--set", t_end),
                          "the reference run");
        result_free(&r);
    }
    const int st = run_and_stop(ARGS("run", g_scene, "--out", run, "--threads", threads, RUN_SETS, "--set", length,
                                     "--set", t_end, "--checkpoint-every", "0.005"), sig);
    assert_int_equal(st, sig == SIGKILL ? 128 + SIGKILL : 130);
    Result r = run_ok(ARGS("resume", run, "--threads", resume_threads, "--quiet"), "pst resume");
    tu_assert_contains(r.err, "pst: resuming");
    result_free(&r);
    if (!strcmp(resume_threads, "2")) assert_two_threads(run);
    assert_same_run(ref, run);
    remove_tree(run);
}

static void test_kill_and_resume(void **state)
{
    (void)state;
    kill_resume("kill", SIGKILL, "1", "1", "geometry.column_length=2", "run.t_end=0.05");
}

static void test_sigint_and_resume(void **state)
{
    (void)state;
    kill_resume("sigint", SIGINT, "1", "1", "geometry.column_length=2", "run.t_end=0.05");
}

/* SIGTERM, as a batch system sends it before a pre-emption: like Ctrl-C. */
static void test_sigterm_and_resume(void **state)
{
    (void)state;
    kill_resume("sigterm", SIGTERM, "1", "1", "geometry.column_length=2", "run.t_end=0.05");
}

/* 4300 mobile grains, above RUN_PARALLEL_MIN_GRAINS, and SNOWDEM_TEAM=fixed:
 * both threads work at every step of the reference and of the resume. */
static void test_two_threads(void **state)
{
    (void)state;
    setenv("SNOWDEM_TEAM", "fixed", 1);
    kill_resume("threads2", SIGKILL, "2", "2", "geometry.column_length=7", "run.t_end=0.025");
    char ref[PATH_LEN];
    snprintf(ref, sizeof ref, "%s/ref-%s-%s", g_dir, "geometry.column_length=7", "run.t_end=0.025");
    assert_two_threads(ref);
    unsetenv("SNOWDEM_TEAM");
}

/* Stopped with one thread, resumed with two (every step on both). */
static void test_other_thread_count(void **state)
{
    (void)state;
    setenv("SNOWDEM_TEAM", "fixed", 1);
    kill_resume("threads12", SIGINT, "1", "2", "geometry.column_length=7", "run.t_end=0.025");
    unsetenv("SNOWDEM_TEAM");
}

/* Frames at the run's events (src/run/frames.h): the copies of the state
 * kept before the onset (every 10 ms at 5 m/s), the onset frame and the end
 * frame across checkpoints every 5 ms. */
static void test_auto_frames(void **state)
{
    (void)state;
    kill_resume("auto", SIGKILL, "1", "1", "output.snapshot_times=auto", "run.t_end=0.08");
}

/* ---- refusals ------------------------------------------------------------------- */

typedef struct {
    unsigned char *d;
    size_t n;
} Image;

static void image_read(const char *path, Image *im)
{
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    struct stat sb;
    assert_int_equal(fstat(fileno(f), &sb), 0);
    im->n = (size_t)sb.st_size;
    im->d = malloc(im->n + 1);
    assert_non_null(im->d);
    assert_int_equal(fread(im->d, 1, im->n, f), im->n);
    fclose(f);
}

static void image_write(const char *path, const Image *im)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    if (im->n) assert_int_equal(fwrite(im->d, 1, im->n, f), im->n);
    assert_int_equal(fclose(f), 0);
}

/* Record name's bytes in the image (the test fails when it has none). */
static unsigned char *field(Image *im, const char *name, uint64_t *size)
{
    const long at = checkpoint_image_field(im->d, im->n, name, size);
    if (at < 0) fail_msg("checkpoint: no record %s", name);
    return im->d + at;
}

/* Element k of record name, of elem bytes, set to the bytes of v. */
static void put(Image *im, const char *name, long k, const void *v, size_t elem)
{
    uint64_t size;
    unsigned char *p = field(im, name, &size);
    if ((uint64_t)(k + 1) * elem > size) fail_msg("checkpoint: %s has %llu bytes, no element %ld", name, (unsigned long long)size, k);
    memcpy(p + (size_t)k * elem, v, elem);
}

static void put_i32(Image *im, const char *name, long k, int32_t v) { put(im, name, k, &v, sizeof v); }
static void put_i64(Image *im, const char *name, long k, int64_t v) { put(im, name, k, &v, sizeof v); }
static void put_f64(Image *im, const char *name, long k, double v) { put(im, name, k, &v, sizeof v); }
static void put_u8(Image *im, const char *name, long k, uint8_t v) { put(im, name, k, &v, sizeof v); }

/* A header member (offset in CheckpointHeader) set to v. */
static void put_header(Image *im, size_t offset, uint64_t v) { memcpy(im->d + offset, &v, sizeof v); }

/* A parameter (offset in Params) set to the bytes of v. */
static void put_param(Image *im, size_t offset, const void *v, size_t n)
{
    memcpy(im->d + sizeof(CheckpointHeader) + offset, v, n);
}

/* Offset, hash and name of a stream's mark (struct StreamMark of checkpoint.c:
 * int64 offset, uint64 hash, char name[256]). */
#define MARK_NAME 16
#define MARK_NAME_LEN 256

static void fill_stream_name(Image *im, const char *stream, const char *name)
{
    uint64_t size;
    unsigned char *p = field(im, stream, &size);
    assert_int_equal(size, MARK_NAME + MARK_NAME_LEN);
    if (name) snprintf((char *)p + MARK_NAME, MARK_NAME_LEN, "%s", name);
    else memset(p + MARK_NAME, 'x', MARK_NAME_LEN); /* no terminator */
}

static void edit_version(Image *im) { put_header(im, offsetof(CheckpointHeader, version), 2); }
static void edit_params_len(Image *im) { put_header(im, offsetof(CheckpointHeader, params_len), 8); }
static void edit_payload_huge(Image *im) { put_header(im, offsetof(CheckpointHeader, payload_len), 4600000000000000000ULL); }
/* params_len + payload_len + 1 wraps to 0 */
static void edit_payload_wrap(Image *im)
{
    put_header(im, offsetof(CheckpointHeader, payload_len), UINT64_MAX - (uint64_t)sizeof(Params));
}
static void edit_trailing(Image *im)
{
    im->d = realloc(im->d, im->n + 1);
    assert_non_null(im->d);
    im->d[im->n++] = 0;
}
static void edit_empty(Image *im) { im->n = 0; }
static void edit_bond_grain(Image *im) { put_i32(im, "sim.b.i", 0, -1); }
static void edit_bond_kind(Image *im) { put_u8(im, "sim.b.kind", 0, 32); }
static void edit_bond_intact(Image *im) { put_u8(im, "sim.b.intact", 0, 7); }
static void edit_contact_count(Image *im) { put_i32(im, "sim.c.n", 0, INT32_MAX); }
static void edit_contact_negative(Image *im) { put_i32(im, "sim.c.n", 0, -1); }
static void edit_contact_grain(Image *im) { put_i32(im, "sim.c.j", 0, 1 << 30); }
static void edit_breaks_negative(Image *im) { put_i32(im, "sim.b.n_log", 0, -5); }
static void edit_series_negative(Image *im) { put_i64(im, "run.ana.ser.n", 0, -1); }
static void edit_points_huge(Image *im) { put_i32(im, "run.ana.ser.advances.n", 0, 1 << 30); }
static void edit_dt_zero(Image *im) { put_f64(im, "sim.dt", 0, 0.0); }
static void edit_dt_negative(Image *im) { put_f64(im, "sim.dt", 0, -1.0); }
static void edit_t_nan(Image *im) { put_f64(im, "sim.t", 0, NAN); }
static void edit_step_negative(Image *im) { put_i64(im, "sim.step", 0, -1); }
static void edit_grain_nan(Image *im) { put_f64(im, "sim.g.x", 0, NAN); }
static void edit_grain_radius(Image *im) { put_f64(im, "sim.g.r", 3, 0.5); }
static void edit_stream_unterminated(Image *im) { fill_stream_name(im, "run.ts", NULL); }
static void edit_stream_offset(Image *im) { put_i64(im, "run.mk", 0, -2); }
static void edit_scene_unterminated(Image *im)
{
    uint64_t size;
    unsigned char *p = field(im, "run.scene", &size);
    memset(p, 'A', (size_t)size);
}
static void edit_front_index(Image *im) { put_i32(im, "run.ana.n_contig", 0, 1 << 20); }
static void edit_next_cut(Image *im) { put_i32(im, "sim.saw.next_cut", 0, -3); }
static void edit_snapshot_index(Image *im) { put_i32(im, "run.frames.next_snap", 0, 99); }
static void edit_snapshot_behind(Image *im) { put_i32(im, "run.frames.next_snap", 0, 0); }
static void edit_next_checkpoint(Image *im) { put_f64(im, "run.next_checkpoint", 0, -1e300); }
static void edit_vtk_behind(Image *im) { put_i64(im, "run.frames.next_tick", 0, 0); }
static void edit_hold_loop(Image *im) { put_f64(im, "run.frames.next_hold", 0, -1e300); }
static void edit_frame_decimals(Image *im)
{
    const int32_t d = 1000000; /* rec[0].decimals (FrameRecord: 7 doubles, then event, what, decimals) */
    put(im, "run.frames.rec", 7 * 2 + 2, &d, sizeof d);
}
static void edit_density(Image *im)
{
    const double v = -1.0;
    put_param(im, offsetof(Params, slab_density), &v, sizeof v);
}
static void edit_times(Image *im)
{
    const int n = 1000;
    put_param(im, offsetof(Params, output_snapshot_times) + offsetof(TimeList, n), &n, sizeof n);
}

/* The stream timeseries.csv renamed "/../victim.txt" (offset 0, the hash of
 * nothing): pst resume used to overwrite DIR/../victim.txt. */
static void edit_victim(Image *im)
{
    fill_stream_name(im, "run.ts", "/../victim.txt");
    put_i64(im, "run.ts", 0, 0);
    const uint64_t empty = 0xcbf29ce484222325ULL; /* FNV-1a 64 of no bytes */
    put(im, "run.ts", 1, &empty, sizeof empty);
}

typedef struct {
    const char *what;
    void (*edit)(Image *im);
    int seal;               /* CK_SEAL_* after the edit */
    const char *expect;     /* in the message */
} Hostile;

static const Hostile HOSTILE[] = {
    { "another format version", edit_version, 0, "format version" },
    { "parameters of another size", edit_params_len, 0, "parameters of another size" },
    { "payload length 4.6e18", edit_payload_huge, 0, "payload length" },
    { "payload length wrapping to 0", edit_payload_wrap, 0, "payload length" },
    { "trailing bytes", edit_trailing, 0, "bytes than its header says" },
    { "an empty file", edit_empty, 0, "not a snowdem checkpoint" },
    { "a bond's grain index -1", edit_bond_grain, CK_SEAL_CHECKSUM, "sim.b.i" },
    { "a bond kind of 32", edit_bond_kind, CK_SEAL_CHECKSUM, "sim.b.kind" },
    { "a bond intact flag of 7", edit_bond_intact, CK_SEAL_CHECKSUM, "sim.b.intact" },
    { "a contact count of 2^31 - 1", edit_contact_count, CK_SEAL_CHECKSUM, "sim.c.n" },
    { "a contact count of -1", edit_contact_negative, CK_SEAL_CHECKSUM, "sim.c.n" },
    { "a contact's grain 2^30", edit_contact_grain, CK_SEAL_CHECKSUM, "sim.c.j" },
    { "a break log of -5 entries", edit_breaks_negative, CK_SEAL_CHECKSUM, "sim.b.n_log" },
    { "-1 analysis samples", edit_series_negative, CK_SEAL_CHECKSUM, "run.ana.ser.n" },
    { "2^30 front advances", edit_points_huge, CK_SEAL_CHECKSUM, "run.ana.ser.advances.n" },
    { "dt = 0", edit_dt_zero, CK_SEAL_CHECKSUM, "sim.dt" },
    { "dt = -1", edit_dt_negative, CK_SEAL_CHECKSUM, "sim.dt" },
    { "t = NaN", edit_t_nan, CK_SEAL_CHECKSUM, "sim.t" },
    { "step -1", edit_step_negative, CK_SEAL_CHECKSUM, "sim.step" },
    { "a grain at x = NaN", edit_grain_nan, CK_SEAL_CHECKSUM, "sim.g.x" },
    { "a grain radius not the scene's", edit_grain_radius, CK_SEAL_CHECKSUM, "sim.g.r" },
    { "a stream name without its terminator", edit_stream_unterminated, CK_SEAL_CHECKSUM, "run.ts" },
    { "a stream offset of -2", edit_stream_offset, CK_SEAL_CHECKSUM, "run.mk" },
    { "run.scene without its terminator", edit_scene_unterminated, CK_SEAL_CHECKSUM, "run.scene" },
    { "a weak-layer front beyond the forms", edit_front_index, CK_SEAL_CHECKSUM, "run.ana.n_contig" },
    { "the saw's next cut -3", edit_next_cut, CK_SEAL_CHECKSUM, "sim.saw.next_cut" },
    { "snapshot 99 of 2 next", edit_snapshot_index, CK_SEAL_CHECKSUM, "run.frames.next_snap" },
    { "snapshot 0 of 2 next at t = 0.025 s", edit_snapshot_behind, CK_SEAL_CHECKSUM, "run.frames.next_snap" },
    { "the next checkpoint at -1e300 s (a hang)", edit_next_checkpoint, CK_SEAL_CHECKSUM, "run.next_checkpoint" },
    { "VTK dumps due since t = 0 again", edit_vtk_behind, CK_SEAL_CHECKSUM, "run.frames.next_tick" },
    { "the next copy of the state at -1e300 s", edit_hold_loop, CK_SEAL_CHECKSUM, "run.frames.next_hold" },
    { "a frame named with 1e6 decimals", edit_frame_decimals, CK_SEAL_CHECKSUM, "run.frames.rec" },
    { "slab.density = -1 in the parameters", edit_density, CK_SEAL_CHECKSUM, "slab.density" },
    { "1000 snapshot times in the parameters", edit_times, CK_SEAL_CHECKSUM, "output.snapshot_times" },
    { "a stream named /../victim.txt", edit_victim, CK_SEAL_CHECKSUM, "run.ts" },
};

static char g_fixture[PATH_LEN];

/* The run every refusal starts from: stopped by SIGINT after its first
 * checkpoint, its outputs committed up to there. */
static void make_fixture(void)
{
    if (g_fixture[0]) return;
    snprintf(g_fixture, sizeof g_fixture, "%s/fixture", g_dir);
    set_keep(0);
    /* at 0.03 s: bonds broken, contacts made, a snapshot written and one due */
    const int st = run_and_stop(ARGS("run", g_scene, "--out", g_fixture, RUN_SETS, "--checkpoint-every", "0.025"), SIGINT);
    assert_int_equal(st, 130);
}

static void copy_file(const char *from, const char *to, long keep_bytes, long flip_at)
{
    FILE *in = fopen(from, "rb"), *out = fopen(to, "wb");
    assert_non_null(in);
    assert_non_null(out);
    int c;
    for (long k = 0; (c = fgetc(in)) != EOF && (keep_bytes < 0 || k < keep_bytes); k++)
        fputc(k == flip_at ? c ^ 0x40 : c, out);
    fclose(in);
    assert_int_equal(fclose(out), 0);
}

/* A copy of the fixture's directory in dir (fresh). */
static void copy_fixture(const char *dir)
{
    remove_tree(dir);
    assert_int_equal(mkdir(dir, 0700), 0);
    DIR *d = opendir(g_fixture);
    assert_non_null(d);
    for (struct dirent *e; (e = readdir(d)) != NULL;) {
        if (e->d_name[0] == '.') continue;
        char a[PATH_LEN + 300], b[PATH_LEN + 300];
        snprintf(a, sizeof a, "%s/%s", g_fixture, e->d_name);
        snprintf(b, sizeof b, "%s/%s", dir, e->d_name);
        copy_file(a, b, -1, -1);
    }
    closedir(d);
}

/* Every file of dir (hidden ones too) as the fixture has it, checkpoint.bin aside. */
static void assert_untouched(const char *dir)
{
    int n_dir = 0, n_fix = 0;
    DIR *d = opendir(dir);
    assert_non_null(d);
    for (struct dirent *e; (e = readdir(d)) != NULL;) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..") || !strcmp(e->d_name, "checkpoint.bin")) continue;
        char a[PATH_LEN + 300], b[PATH_LEN + 300];
        snprintf(a, sizeof a, "%s/%s", dir, e->d_name);
        snprintf(b, sizeof b, "%s/%s", g_fixture, e->d_name);
        char *ta = slurp_file(a), *tb = slurp_file(b);
        if (!tb || strcmp(ta, tb)) fail_msg("%s was written by a refused resume", a);
        free(ta);
        free(tb);
        n_dir++;
    }
    closedir(d);
    d = opendir(g_fixture);
    for (struct dirent *e; (e = readdir(d)) != NULL;) n_fix += e->d_name[0] != '.' && strcmp(e->d_name, "checkpoint.bin");
    closedir(d);
    assert_int_equal(n_dir, n_fix);
}

/* pst resume dir: exit 2 with frag in its message, within the bounds. */
static void expect_refused_by(const char *prog, const char *dir, const char *what, const char *frag)
{
    Result r = run_child(prog, ARGS("resume", dir, "--quiet", "--threads", "1"), g_dir, 60.0, "pst resume");
    print_message("    %-42s exit %d, %.3f s CPU, %ld kB: %.*s", what, r.status, r.cpu_s, r.maxrss_kb,
                  (int)strcspn(r.err, "\n") + 1, r.err);
    if (r.status != 2 || !strstr(r.err, frag)) print_error("%s: status %d, stderr: %s\n", what, r.status, r.err);
    assert_int_equal(r.status, 2);
    tu_assert_contains(r.err, frag);
    assert_true(r.cpu_s < REFUSAL_CPU_S);
    assert_true(r.maxrss_kb < REFUSAL_RSS_KB);
    result_free(&r);
}

static void expect_refused(const char *dir, const char *what, const char *frag)
{
    expect_refused_by(g_pst, dir, what, frag);
}

/* The edits of issue 21, each on a fresh copy of the fixture. */
static void test_hostile_checkpoints(void **state)
{
    (void)state;
    make_fixture();
    char run[PATH_LEN], ck[PATH_LEN + 32], fix_ck[PATH_LEN + 32], victim[PATH_LEN + 32];
    snprintf(run, sizeof run, "%s/hostile", g_dir);
    snprintf(ck, sizeof ck, "%s/checkpoint.bin", run);
    snprintf(fix_ck, sizeof fix_ck, "%s/checkpoint.bin", g_fixture);
    snprintf(victim, sizeof victim, "%s/victim.txt", g_dir);
    FILE *f = fopen(victim, "w");
    assert_non_null(f);
    fputs("a file outside the run directory\n", f);
    assert_int_equal(fclose(f), 0);
    for (size_t k = 0; k < sizeof HOSTILE / sizeof HOSTILE[0]; k++) {
        const Hostile *h = &HOSTILE[k];
        copy_fixture(run);
        Image im;
        image_read(fix_ck, &im);
        h->edit(&im);
        if (h->seal) checkpoint_image_seal(im.d, im.n, h->seal);
        image_write(ck, &im);
        free(im.d);
        expect_refused(run, h->what, h->expect);
        assert_untouched(run);
        char *text = slurp_file(victim);
        assert_string_equal(text, "a file outside the run directory\n");
        free(text);
    }
    unlink(victim);
    remove_tree(run);
}

/* No checkpoint, a truncated, a corrupted one, another magic, another build. */
static void test_refusals(void **state)
{
    (void)state;
    make_fixture();
    char run[PATH_LEN], ck[PATH_LEN + 32], saved[PATH_LEN + 32], other[PATH_LEN + 32];
    snprintf(run, sizeof run, "%s/refused", g_dir);
    expect_refused(run, "no directory", "no checkpoint to resume");
    copy_fixture(run);
    snprintf(ck, sizeof ck, "%s/checkpoint.bin", run);
    snprintf(saved, sizeof saved, "%s/checkpoint.bin", g_fixture);
    struct stat sb;
    assert_int_equal(stat(saved, &sb), 0);
    copy_file(saved, ck, (long)sb.st_size / 2, -1);
    expect_refused(run, "truncated", "truncated");
    copy_file(saved, ck, -1, (long)sb.st_size - 100);
    expect_refused(run, "a flipped bit", "corrupted");
    copy_file(saved, ck, -1, 3);
    expect_refused(run, "another magic", "not a snowdem checkpoint");
    /* another build: the same program with one more byte */
    snprintf(other, sizeof other, "%s/pst-other", g_dir);
    copy_file(g_pst, other, -1, -1);
    FILE *f = fopen(other, "ab");
    assert_non_null(f);
    fputc(0, f);
    fclose(f);
    assert_int_equal(chmod(other, 0755), 0);
    copy_file(saved, ck, -1, -1);
    expect_refused_by(other, run, "another build", "written by another build of pst");
    unlink(other);
    assert_untouched(run);
    remove_tree(run);
}

/* An output edited after the checkpoint: the resume would append to a file
 * that is not the run's. */
static void test_outputs_edited(void **state)
{
    (void)state;
    make_fixture();
    static const char *const streams[] = { "markers.csv", "timeseries.csv", "analysis.csv" };
    char run[PATH_LEN], path[PATH_LEN + 64];
    snprintf(run, sizeof run, "%s/edited", g_dir);
    for (size_t k = 0; k < sizeof streams / sizeof streams[0]; k++) {
        copy_fixture(run);
        snprintf(path, sizeof path, "%s/%s", run, streams[k]);
        struct stat sb;
        assert_int_equal(stat(path, &sb), 0);
        char fixture_file[PATH_LEN + 64];
        snprintf(fixture_file, sizeof fixture_file, "%s/%s", g_fixture, streams[k]);
        copy_file(fixture_file, path, -1, (long)sb.st_size / 2); /* one byte changed */
        expect_refused(run, streams[k], "changed since the checkpoint");
        copy_file(fixture_file, path, (long)sb.st_size / 2, -1); /* cut short */
        expect_refused(run, streams[k], "shorter");
        unlink(path);
        expect_refused(run, streams[k], "cannot resume it");
    }
    remove_tree(run);
}

/* A finished run deletes its checkpoint; resuming it, or a checkpoint kept
 * at the end of a run, is refused. */
static void test_finished_run(void **state)
{
    (void)state;
    char run[PATH_LEN], ck[PATH_LEN + 32];
    snprintf(run, sizeof run, "%s/finished", g_dir);
    snprintf(ck, sizeof ck, "%s/checkpoint.bin", run);
    set_keep(0);
    Result r = run_ok(ARGS("run", g_scene, "--out", run, RUN_SETS, "--checkpoint-every", "0.005"), "a finished run");
    result_free(&r);
    assert_false(exists(ck));
    expect_refused(run, "a finished run", "no checkpoint to resume");
    set_keep(1);
    r = run_ok(ARGS("run", g_scene, "--out", run, RUN_SETS, "--checkpoint-every", "0.005"), "a finished run, kept");
    result_free(&r);
    set_keep(0);
    assert_true(exists(ck));
    expect_refused(run, "the final checkpoint of a run", "finished");
    remove_tree(run);
}

int main(void)
{
    if (find_pst("test_checkpoint", 1, g_root, sizeof g_root, g_pst, sizeof g_pst)) return 1;
    snprintf(g_scene, sizeof g_scene, "%s/params/pst_default.ini", g_root);
    g_dir = make_temp_dir("checkpoint");
    if (!g_dir) return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_member_listed), cmocka_unit_test(test_kill_and_resume),
        cmocka_unit_test(test_sigint_and_resume),   cmocka_unit_test(test_sigterm_and_resume),
        cmocka_unit_test(test_two_threads),         cmocka_unit_test(test_other_thread_count),
        cmocka_unit_test(test_auto_frames),         cmocka_unit_test(test_hostile_checkpoints),
        cmocka_unit_test(test_refusals),            cmocka_unit_test(test_outputs_edited),
        cmocka_unit_test(test_finished_run),
    };
    const int failed = cmocka_run_group_tests(tests, NULL, NULL);
    remove_tree(g_dir); /* a static buffer (fsutil.h) */
    return failed;
}
