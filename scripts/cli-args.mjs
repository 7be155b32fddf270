// Command-line options of the scripts: `--name value` and bare `--flag`.
export const argv = process.argv.slice(2);

/** The value after `name` on the command line, or `fallback` when `name` is absent. */
export function opt(name, fallback) {
  const k = argv.indexOf(name);
  return k < 0 ? fallback : argv[k + 1];
}
