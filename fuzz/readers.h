/* readers.h -- owns the fuzz entry points: one function per reader of a file
 * a user (or an attacker) can hand to pst, each doing what pst does with the
 * file, in process (no bin/pst re-launch).  fuzz/harness.c runs one under
 * AFL++; tests/test_fuzz_inputs.c runs every seed and every crash ever found
 * (fuzz/seeds/, fuzz/crashes/) through them in `make test`.
 *
 *   scene       params_read_file, params_check            (pst run SCENE.ini)
 *   sweep       sweep_parse, sweep_expand (full, quick)   (pst sweep FILE.ini)
 *   markers     rows_from_csv, the crack-speed analysis, h_c and the rebound
 *                                                         (pst speed MARKERS.csv)
 *   caaml       caaml_read, the slab's density and the questions of every PST
 *                                                         (pst advise --caaml)
 *   json        record_read_summary and the quantities sweeps and advise read
 *   checkpoint  checkpoint_load/params/restore after run_prepare, then a few
 *               steps of the resumed run                  (pst resume DIR)
 *
 * A checkpoint input is one mode byte and the checkpoint's bytes: the image
 * is written into a fresh run directory beside the streamed files of the
 * seeds' run ($FUZZ_CHECKPOINT_DATA, default fuzz/data/checkpoint/), with
 * this program's binary hash,
 * and with a recomputed checksum (mode & 1) and payload length (mode & 2):
 * the fuzzer then explores the validation behind them.
 */
#ifndef SNOWDEM_FUZZ_READERS_H
#define SNOWDEM_FUZZ_READERS_H

/* Runs reader `name` on the file at path: 0 accepted, 1 refused (with a
 * message on stderr), -1 no such reader.  Crashes and sanitizer reports are
 * what a campaign looks for. */
int fuzz_reader(const char *name, const char *path);

/* The readers' names, NULL-terminated. */
extern const char *const FUZZ_READERS[];

#endif
