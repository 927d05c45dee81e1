/**
 * Checks that the example scenes in scenes/*.rt, taken together, use every key
 * of every block of the .rt format at least once.
 *
 *   npx tsx scripts/check-key-coverage.ts [folder]   (default: scenes/)
 *
 * A deliberately simple, regex-based reader (not the app's parser): a block
 * name line (`item`, or `item {`), then `key value…` lines until `}`. Comments
 * (`#` to end of line) and CRLF are ignored. Prints the keys no scene uses and
 * exits 1 if there are any. Keys outside the list are reported as warnings
 * (a typo in a scene would otherwise pass silently), as are the few value
 * variants the scene set is meant to show (each item type, pnoise 1/2/3,
 * highdef with one and with two numbers, a group with size_mul ≠ 1).
 */
import { readdirSync, readFileSync } from "node:fs";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";

// Optional argument: another folder of .rt files to check.
const SCENES_DIR = process.argv[2] ?? join(dirname(fileURLToPath(import.meta.url)), "..", "scenes");

const KEYS: Record<string, string[]> = {
  global: ["width", "height", "distscreen", "highdef", "sampling", "sampling_threshold", "max_reflect", "l_color", "l_intensity",
    "integrator", "spp", "bounces", "sky", "sky_power", "exposure"],
  eye: ["coords", "rot", "aperture", "focus"],
  light: ["coords", "color", "size", "samples", "power"],
  item: [
    "type", "coords", "rot", "radius", "color", "color2", "reflect", "opacity", "brightness",
    "intensity", "limits", "checkerboard", "tex", "tex_rep", "tex_coef", "tex_cut",
    "tex_color_cut", "pnoise", "pnoise_freq", "pnoise_octave", "pnoise_pers", "group_id", "portal_id",
    "refract_index", "scale", "mesh", "smooth", "emit", "emit_power", "roughness",
  ],
  group: ["id", "coords", "rot", "size_mul"],
};

interface Use {
  file: string;
  line: number;
  block: string;
  key: string;
  values: string[];
}

function readScene(file: string, text: string): Use[] {
  const uses: Use[] = [];
  let pending: string | null = null; // a block name seen, its `{` not yet
  let block: string | null = null; // inside this block
  text.split(/\r?\n/).forEach((raw, i) => {
    const line = raw.replace(/#.*$/, "").trim();
    if (line === "") return;
    if (block === null) {
      const m = /^([A-Za-z_]+)\s*(\{)?$/.exec(line);
      if (m) {
        if (m[2]) block = m[1]!;
        else pending = m[1]!;
      } else if (line === "{" && pending !== null) {
        block = pending;
        pending = null;
      } else {
        console.warn(`${file}:${i + 1}: not a block start: ${line}`);
      }
      return;
    }
    if (line.startsWith("}")) {
      block = null;
      return;
    }
    const [key, ...values] = line.split(/\s+/);
    uses.push({ file, line: i + 1, block, key: key!, values });
  });
  if (block !== null) console.warn(`${file}: block "${block}" is not closed`);
  return uses;
}

const files = readdirSync(SCENES_DIR)
  .filter((f) => f.endsWith(".rt"))
  .sort();
const uses = files.flatMap((f) => readScene(f, readFileSync(join(SCENES_DIR, f), "utf8")));

// Which scenes use each (block, key).
const usedBy = new Map<string, Set<string>>();
for (const u of uses) {
  const id = `${u.block}.${u.key}`;
  if (!usedBy.has(id)) usedBy.set(id, new Set());
  usedBy.get(id)!.add(u.file.replace(/\.rt$/, ""));
}

const missing: string[] = [];
for (const [block, keys] of Object.entries(KEYS)) {
  for (const key of keys) {
    const scenes = usedBy.get(`${block}.${key}`);
    if (scenes) console.log(`  ok  ${`${block}.${key}`.padEnd(20)} ${[...scenes].join(", ")}`);
    else missing.push(`${block}.${key}`);
  }
}

// Keys outside the list: warnings only.
for (const u of uses) {
  if (!(u.block in KEYS)) console.warn(`warning: ${u.file}:${u.line}: unknown block "${u.block}"`);
  else if (!KEYS[u.block]!.includes(u.key)) console.warn(`warning: ${u.file}:${u.line}: unknown key ${u.block}.${u.key}`);
}

// Value variants the scene set is meant to show: warnings only.
const has = (pred: (u: Use) => boolean): boolean => uses.some(pred);
const variants: [string, boolean][] = [
  ...["plane", "sphere", "cylinder", "cone", "portal", "mesh"].map(
    (t): [string, boolean] => [`item.type ${t}`, has((u) => u.key === "type" && u.values[0] === t)],
  ),
  ...["1", "2", "3"].map(
    (n): [string, boolean] => [`item.pnoise ${n}`, has((u) => u.key === "pnoise" && u.values[0] === n)],
  ),
  ["global.highdef with 1 number", has((u) => u.key === "highdef" && u.values.length === 1)],
  ["global.highdef with 2 numbers", has((u) => u.key === "highdef" && u.values.length === 2)],
  ["global.highdef > 1", has((u) => u.key === "highdef" && Number(u.values[0]) > 1)],
  ["global.highdef < 1", has((u) => u.key === "highdef" && Number(u.values[0]) < 1)],
  ["item.smooth 1", has((u) => u.key === "smooth" && u.values[0] === "1")],
  ["group.size_mul != 1", has((u) => u.block === "group" && u.key === "size_mul" && Number(u.values[0]) !== 1)],
];
for (const [what, ok] of variants) if (!ok) console.warn(`warning: no scene shows ${what}`);

console.log(`${files.length} scenes, ${uses.length} key lines`);
if (missing.length > 0) {
  console.error(`keys used by no scene: ${missing.join(" ")}`);
  process.exit(1);
}
console.log("every key is used by at least one scene");
