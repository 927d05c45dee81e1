/**
 * What `rt-render check` leaves for people and CI systems: a report folder (for each failing
 * scene its actual, expected and diff PNGs, and an `index.html` showing them side by side, with
 * relative paths so it opens from disk or from an unpacked CI artifact), and JUnit XML, one test
 * case per scene, which GitHub, GitLab and Jenkins read.
 */

/** The outcome of checking one scene. */
export type CheckStatus = 'passed' | 'failed' | 'error' | 'updated';

export interface CheckResult {
  /** The scene file as named on the command line, and its name (the file name without `.rt`). */
  readonly scene: string;
  readonly name: string;
  readonly status: CheckStatus;
  /** One line: why it failed, or what passed. */
  readonly message: string;
  /** Figures for the failure's body (label, value), in order. */
  readonly figures: readonly (readonly [string, string])[];
  /** The report's images of this scene, as file names inside the report folder. */
  readonly images: { readonly actual?: string; readonly expected?: string; readonly diff?: string };
  readonly seconds: number;
}

/** The report's file names of a scene's images. */
export const reportImageName = (name: string, which: 'actual' | 'expected' | 'diff') => `${name}-${which}.png`;

const escapeXml = (text: string) =>
  text.replace(/[&<>"']/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;', "'": '&apos;' })[c]!).replace(/[\u0000-\u0008\u000b\u000c\u000e-\u001f]/g, '');
const escapeHtml = escapeXml;
/** A file name as a relative URL (a `#` or `?` in it would otherwise cut it). */
const relativeUrl = (file: string) => file.split('/').map(encodeURIComponent).join('/');

/** The JUnit XML of a check: one suite, one test case per scene. */
export function junitXml(results: readonly CheckResult[], seconds: number, timestamp: Date): string {
  const failures = results.filter((r) => r.status === 'failed').length;
  const errors = results.filter((r) => r.status === 'error').length;
  const counts = `tests="${results.length}" failures="${failures}" errors="${errors}" skipped="0" time="${seconds.toFixed(3)}"`;
  const lines = [
    '<?xml version="1.0" encoding="UTF-8"?>',
    `<testsuites name="rt-render check" ${counts}>`,
    `  <testsuite name="rt-render check" ${counts} timestamp="${timestamp.toISOString().slice(0, 19)}">`,
  ];
  for (const result of results) {
    const open = `    <testcase classname="rt-render check" name="${escapeXml(result.name)}" file="${escapeXml(result.scene)}" time="${result.seconds.toFixed(3)}"`;
    if (result.status === 'passed' || result.status === 'updated') {
      lines.push(`${open}/>`);
      continue;
    }
    const element = result.status === 'failed' ? 'failure' : 'error';
    const body = result.figures.map(([label, value]) => `${label}: ${value}`).join('\n');
    lines.push(`${open}>`);
    lines.push(`      <${element} message="${escapeXml(result.message)}" type="${result.status === 'failed' ? 'image-mismatch' : 'scene-error'}">${escapeXml(body)}</${element}>`);
    // GitLab shows these as the test case's attachments; for everyone else they say where to look.
    const attachments = Object.values(result.images).filter((file): file is string => file !== undefined);
    if (attachments.length > 0) lines.push(`      <system-out>${attachments.map((file) => escapeXml(`[[ATTACHMENT|${file}]]`)).join('\n')}</system-out>`);
    lines.push('    </testcase>');
  }
  lines.push('  </testsuite>', '</testsuites>', '');
  return lines.join('\n');
}

/** The report's `index.html`: every failing scene's images side by side, then the scenes that passed. */
export function reportHtml(results: readonly CheckResult[], options: { readonly golden: string; readonly threshold: number; readonly allowed: string }): string {
  const failing = results.filter((r) => r.status === 'failed' || r.status === 'error');
  const passing = results.filter((r) => r.status === 'passed' || r.status === 'updated');
  const figure = (file: string | undefined, caption: string) =>
    file
      ? `<figure><a href="${relativeUrl(file)}"><img src="${relativeUrl(file)}" alt="${escapeHtml(caption)}"></a><figcaption>${escapeHtml(caption)}</figcaption></figure>`
      : `<figure class="none"><div>no ${escapeHtml(caption)} image</div><figcaption>${escapeHtml(caption)}</figcaption></figure>`;
  const sections = failing.map(
    (r) => `<section class="${r.status}" id="${escapeHtml(r.name)}">
<h2>${escapeHtml(r.name)} <small>${escapeHtml(r.scene)}</small></h2>
<p class="message">${escapeHtml(r.message)}</p>
${r.figures.length > 0 ? `<dl>${r.figures.map(([label, value]) => `<dt>${escapeHtml(label)}</dt><dd>${escapeHtml(value)}</dd>`).join('')}</dl>` : ''}
<div class="images">${figure(r.images.actual, 'actual')}${figure(r.images.expected, 'expected')}${figure(r.images.diff, 'diff')}</div>
</section>`,
  );
  const summary = `${results.length} scene${results.length === 1 ? '' : 's'}: ${passing.length} passed, ${failing.length} failed`;
  return `<!doctype html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>rt-render check: ${escapeHtml(summary)}</title>
<style>
body { font: 14px/1.4 system-ui, sans-serif; margin: 1.5em; color: #222; }
h1 { font-size: 1.3em; } h2 { font-size: 1.1em; margin-bottom: 0.2em; } small { color: #666; font-weight: normal; }
section { border-top: 1px solid #ccc; padding: 0.5em 0 1em; }
.message { color: #a00; margin: 0.2em 0; }
dl { display: grid; grid-template-columns: max-content auto; gap: 0 1em; margin: 0.4em 0; } dt { color: #666; } dd { margin: 0; }
.images { display: flex; gap: 1em; align-items: flex-start; }
figure { margin: 0; flex: 0 1 auto; min-width: 0; } figure img { max-width: 100%; image-rendering: pixelated; border: 1px solid #ccc; display: block; }
figure.none div { width: 12em; height: 6em; display: grid; place-items: center; border: 1px dashed #aaa; color: #666; }
figcaption { text-align: center; color: #444; }
</style>
</head>
<body>
<h1>rt-render check: ${escapeHtml(summary)}</h1>
<p>Goldens from <code>${escapeHtml(options.golden)}</code>; a pixel differs when a channel differs by more than ${options.threshold}; ${escapeHtml(options.allowed)} may differ. In each diff the differing pixels are red over a dimmed copy of the golden.</p>
${sections.join('\n')}
${passing.length > 0 ? `<h2>Passed</h2>\n<ul class="passed">${passing.map((r) => `<li>${escapeHtml(r.name)}${r.status === 'updated' ? ' (golden written)' : ''}</li>`).join('')}</ul>` : ''}
</body>
</html>
`;
}
