/** Modules the build makes (see vite.config.ts). */
declare module 'virtual:scene-language-reference' {
  /** docs/scene-language.md as HTML. */
  const html: string;
  export default html;
}
