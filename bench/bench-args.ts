/**
 * A bench's own command-line words: `option` takes `--name VALUE` out of `args` and returns the
 * value (undefined when absent), `flag` takes `--name` out and says whether it was there, so that
 * what is left over can be checked for words the bench does not know.
 */
export function argumentTaker(args: string[]): { option(name: string): string | undefined; flag(name: string): boolean } {
  return {
    option(name) {
      const at = args.indexOf(name);
      if (at < 0) return undefined;
      const value = args[at + 1];
      args.splice(at, 2);
      return value;
    },
    flag(name) {
      const at = args.indexOf(name);
      if (at >= 0) args.splice(at, 1);
      return at >= 0;
    },
  };
}
