// Runs a wasm32-wasip1 command-line program under node's built-in WASI (preview1), with the
// process's stdin/stdout/stderr and exit code — e.g. the headless rkhs-mrac CLI built by
// scripts/bench-wasm.sh:
//
//   node scripts/wasi-run.mjs [--warm N] [--dir DIR]... MODULE.wasm [ARGS...]
//
// `--warm N` runs the program N times first, with its stdout and stderr discarded, on fresh
// instances of the same compiled module, and then once more as the run that counts: V8 keeps the
// code it has moved up to TurboFan in the module, so the last run executes what a page that has
// been open for a while executes (bench-wasm.sh's `wasm-warm` column). The warm-up runs get the
// same arguments, files and environment; a warm-up run that fails ends it with that exit code.
// Each `--dir DIR` makes the host directory DIR (made absolute) visible to the program under the
// same absolute path, so pass the program absolute file names inside those directories. Without
// `--dir` the program sees no files at all. The program's environment is empty (no host
// variables leak in); its argv[0] is the module's file name.
import { readFile } from "node:fs/promises";
import { openSync, closeSync } from "node:fs";
import { resolve, basename } from "node:path";
import process from "node:process";

// Node 20 flags `node:wasi` as experimental on every run; the notice is noise on a benchmark's
// stderr, and no other warning is dropped.
const emitWarning = process.emitWarning.bind(process);
process.emitWarning = (warning, ...rest) => {
    const type = typeof rest[0] === "string" ? rest[0] : rest[0]?.type;
    if (type === "ExperimentalWarning" && String(warning).includes("WASI")) return;
    emitWarning(warning, ...rest);
};
const { WASI } = await import("node:wasi");

const usage = "usage: node scripts/wasi-run.mjs [--warm N] [--dir DIR]... MODULE.wasm [ARGS...]";
const argv = process.argv.slice(2);
const preopens = {};
let warm = 0;
if (argv[0] === "--warm") {
    if (!/^[0-9]+$/.test(argv[1] ?? "")) {
        console.error(`wasi-run: --warm needs a count\n${usage}`);
        process.exit(2);
    }
    warm = Number(argv[1]);
    argv.splice(0, 2);
}
while (argv[0] === "--dir") {
    if (argv.length < 2) {
        console.error(`wasi-run: --dir needs a directory\n${usage}`);
        process.exit(2);
    }
    const dir = resolve(argv[1]);
    preopens[dir] = dir;
    argv.splice(0, 2);
}
const modulePath = argv.shift();
if (!modulePath || modulePath.startsWith("-")) {
    console.error(usage);
    process.exit(2);
}

let bytes;
try {
    bytes = await readFile(modulePath);
} catch (e) {
    console.error(`wasi-run: cannot read ${modulePath}: ${e.message}`);
    process.exit(2);
}
const module = await WebAssembly.compile(bytes);
// One run of the program on a fresh instance; `quiet` sends its stdout and stderr to /dev/null.
async function run(quiet) {
    const sink = quiet ? openSync("/dev/null", "w") : undefined;
    const wasi = new WASI({
        version: "preview1",
        args: [basename(modulePath), ...argv],
        env: {},
        preopens,
        // `proc_exit` returns from `start` with the code instead of ending node mid-write.
        returnOnExit: true,
        ...(quiet ? { stdout: sink, stderr: sink } : {}),
    });
    const instance = await WebAssembly.instantiate(module, wasi.getImportObject());
    const code = wasi.start(instance);
    if (quiet) closeSync(sink);
    return code;
}
for (let i = 0; i < warm; i++) {
    const code = await run(true);
    if (code !== 0) {
        console.error(`wasi-run: warm-up run ${i + 1} exited with ${code}`);
        process.exit(code);
    }
}
process.exitCode = await run(false);
