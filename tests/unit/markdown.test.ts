import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { markdownToHtml } from '../../scripts/markdown.ts';

describe('the reference as HTML', () => {
  it('reads headings, paragraphs, lists, tables, code and inline markup', () => {
    const html = markdownToHtml(
      '# The `.rt` language\n<!-- generated -->\n\nA scene is\nblocks.\n\n- **Numbers** are `1e-3`\n  or more\n- two\n\n' +
        '| key | meaning |\n|---|---|\n| `width` | Width <b> |\n\n```\nitem {\n  type <x>\n}\n```\n## Blocks and keys\n',
    );
    expect(html).toBe(
      [
        '<h1 id="the-rt-language">The <code>.rt</code> language</h1>',
        '<p>A scene is blocks.</p>',
        '<ul><li><strong>Numbers</strong> are <code>1e-3</code> or more</li><li>two</li></ul>',
        '<table><thead><tr><th>key</th><th>meaning</th></tr></thead><tbody><tr><td><code>width</code></td><td>Width &lt;b&gt;</td></tr></tbody></table>',
        '<pre><code>item {\n  type &lt;x&gt;\n}</code></pre>',
        '<h2 id="blocks-and-keys">Blocks and keys</h2>',
      ].join('\n'),
    );
  });

  it('keeps only in-page and web links', () => {
    expect(markdownToHtml('[a](#keys) [b](https://example.org) [c](javascript:void)')).toBe(
      '<p><a href="#keys">a</a> <a href="https://example.org">b</a> c</p>',
    );
  });

  it('turns the generated reference into markup with every key of it and no stray Markdown', () => {
    const markdown = readFileSync(new URL('../../docs/scene-language.md', import.meta.url), 'utf8');
    const html = markdownToHtml(markdown);
    for (const key of ['width', 'highdef', 'pnoise_octave', 'portal_id', 'size_mul']) expect(html).toContain(`<code>${key}</code>`);
    expect(html).not.toMatch(/\|---|```|\*\*|^#/m);
    expect(html).not.toContain('<!--');
  });
});
