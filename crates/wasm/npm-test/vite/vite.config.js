// Vite build of the page's test (test-npm.sh copies app.js and checks.js next to this file).
// Vite follows the package's `new URL('./pitsil_bg.wasm', import.meta.url)` and
// `new Worker(new URL('./worker.js', import.meta.url))` into assets of its own; the dev server's
// dependency pre-bundling would lose them, hence the exclude (as the package's README says).
export default {
  base: './',
  optimizeDeps: { exclude: ['pitsil'] },
  worker: { format: 'es' },
  build: { target: 'es2022', outDir: '../vite-dist', emptyOutDir: true },
};
