// Runs a wasm32-wasip1 command-line program under node's built-in WASI (preview1), with the
// process's stdin/stdout/stderr and exit code — e.g. the headless rkhs-mrac CLI built by
// scripts/bench-wasm.sh:
//
//   node scripts/wasi-run.mjs [--dir DIR]... MODULE.wasm [ARGS...]
//
// Each `--dir DIR` makes the host directory DIR (made absolute) visible to the program under the
// same absolute path, so pass the program absolute file names inside those directories. Without
// `--dir` the program sees no files at all. The program's environment is empty (no host
// variables leak in); its argv[0] is the module's file name.
import { readFile } from "node:fs/promises";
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

const usage = "usage: node scripts/wasi-run.mjs [--dir DIR]... MODULE.wasm [ARGS...]";
const argv = process.argv.slice(2);
const preopens = {};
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
const wasi = new WASI({
    version: "preview1",
    args: [basename(modulePath), ...argv],
    env: {},
    preopens,
    // `proc_exit` returns from `start` with the code instead of ending node mid-write.
    returnOnExit: true,
});
const module = await WebAssembly.compile(bytes);
const instance = await WebAssembly.instantiate(module, wasi.getImportObject());
process.exitCode = wasi.start(instance);
