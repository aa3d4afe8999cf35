/**
 * Vite config for the page. `base: './'` makes every URL relative, so the built
 * dist/ works from any static host (GitHub Pages project paths included) with no
 * special headers. Workers are ES modules (they import the sim and evolve cores).
 */
import { defineConfig } from 'vite';

export default defineConfig({
  base: './',
  build: {
    outDir: 'dist',
    target: 'es2022',
    // The wasm is fetched by URL (?url), never inlined: it must stay one cached file.
    assetsInlineLimit: 0,
    chunkSizeWarningLimit: 1500,
  },
  worker: { format: 'es' },
  server: { host: '127.0.0.1' },
  preview: { host: '127.0.0.1' },
});
