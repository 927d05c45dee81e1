import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { KEYS } from '../../src/scene-lang/index.ts';
import { languageReference } from '../../src/scene-lang/reference.ts';
import { REPO_ROOT } from '../support/shared.ts';

describe('the scene-language reference', () => {
  it('is the committed docs/scene-language.md (run `npm run docs` after changing the key table)', () => {
    expect(readFileSync(join(REPO_ROOT, 'docs/scene-language.md'), 'utf8')).toBe(languageReference());
  });

  it('documents every key of the table', () => {
    const text = languageReference();
    for (const spec of KEYS) expect(text).toContain(`| \`${spec.key}\` |`);
  });
});

describe('the reference\'s example', () => {
  it('is a scene that compiles with no diagnostics', async () => {
    const { build } = await import('../support/scenes.ts');
    const example = /```\n([\s\S]*?)```/.exec(languageReference())?.[1];
    expect(example).toBeDefined();
    const built = build(example!);
    expect(built.diagnostics).toEqual([]);
    expect(built.scene?.items.count).toBe(2);
  });
});

describe('the bad-input catalogue', () => {
  it('has a row in docs/bad-inputs.md for every class in tests/catalogue/bad-inputs.ts, and no other', async () => {
    const { BAD_INPUTS } = await import('../catalogue/bad-inputs.ts');
    const documented = [...readFileSync(join(REPO_ROOT, 'docs/bad-inputs.md'), 'utf8').matchAll(/^\| `([a-z0-9-]+)` \|/gm)].map((m) => m[1]);
    expect(documented.sort()).toEqual(BAD_INPUTS.map((row) => row.id).sort());
  });
});
