/**
 * Counts, per Math function, the arguments for which Node's V8 and the browser's (the e2e tests'
 * Chromium) round differently. The same deterministic arguments (xorshift draws mapped to ranges the
 * cores use) are evaluated in this process and in a Chromium page; results are compared bit for bit.
 *   npx tsx scripts/math-compare.ts [N]        (default N = 100000 arguments per range)
 * With ARACHNE_MATH_IMPL=det it compares src/core/det-math.ts the same way (bundled into the page).
 */
import { launchBrowser } from '../tests/e2e/browser.js';

const N = Number(process.argv[2] ?? 100_000);

/** Runs in both engines: only exact arithmetic builds the arguments. Returns results per case. */
function evaluateAll(n: number, impl: Record<string, (...a: number[]) => number>): Record<string, number[]> {
  let s = 0x9e3779b9 >>> 0;
  const u = (): number => { s ^= s << 13; s >>>= 0; s ^= s >>> 17; s ^= s << 5; s >>>= 0; return s / 4294967296; };
  const r = (lo: number, hi: number): number => lo + (hi - lo) * u();
  const cases: [string, string, () => number[]][] = [
    ['exp', 'exp [-50,50]', () => [r(-50, 50)]],
    ['exp', 'exp [-5,5]', () => [r(-5, 5)]],
    ['sin', 'sin [-10,10]', () => [r(-10, 10)]],
    ['sin', 'sin [-1e3,1e3]', () => [r(-1000, 1000)]],
    ['cos', 'cos [-10,10]', () => [r(-10, 10)]],
    ['cos', 'cos [-1e3,1e3]', () => [r(-1000, 1000)]],
    ['log', 'log (0,100]', () => [r(1e-12, 100)]],
    ['log', 'log [1,2]', () => [r(1, 2)]],
    ['tanh', 'tanh [-20,20]', () => [r(-20, 20)]],
    ['tanh', 'tanh [-2,2]', () => [r(-2, 2)]],
    ['atan2', 'atan2 [-1,1]^2', () => [r(-1, 1), r(-1, 1)]],
    ['asin', 'asin [-1,1]', () => [r(-1, 1)]],
    ['acos', 'acos [-1,1]', () => [r(-1, 1)]],
    ['atan', 'atan [-10,10]', () => [r(-10, 10)]],
    ['pow', 'pow (0,10]x[-5,5]', () => [r(1e-9, 10), r(-5, 5)]],
    ['square', 'x ** 2 vs x * x [-10,10]', () => [r(-10, 10)]],
    ['hypot', 'hypot 2 args [-10,10]', () => [r(-10, 10), r(-10, 10)]],
    ['hypot', 'hypot 3 args [-10,10]', () => [r(-10, 10), r(-10, 10), r(-10, 10)]],
    ['sqrt', 'sqrt [0,100]', () => [r(0, 100)]],
    ['log1p', 'log1p [-0.5,10]', () => [r(-0.5, 10)]],
    ['expm1', 'expm1 [-5,5]', () => [r(-5, 5)]],
  ];
  const out: Record<string, number[]> = {};
  for (const [fn, label, arg] of cases) {
    // det-math has hypot2 / hypot3 for Math.hypot. 'square' is 0 where x ** 2 equals x * x, else 1.
    const f = fn === 'square' ? (x: number) => (Object.is(x ** 2, x * x) ? 0 : 1) : impl[fn] ?? (fn === 'hypot' && impl.hypot2 ? (...a: number[]) => (a.length === 2 ? impl.hypot2(a[0], a[1]) : impl.hypot3(a[0], a[1], a[2])) : undefined);
    if (!f) continue;
    const res = new Array<number>(n);
    for (let i = 0; i < n; i++) res[i] = f(...arg());
    out[label] = res;
  }
  return out;
}

async function main(): Promise<void> {
  const useDet = process.env.ARACHNE_MATH_IMPL === 'det';
  let nodeImpl: Record<string, (...a: number[]) => number> = Math as unknown as Record<string, (...a: number[]) => number>;
  let pageScript = '';
  if (useDet) {
    const det = await import('../src/core/det-math.js');
    nodeImpl = det as unknown as Record<string, (...a: number[]) => number>;
    const { build } = await import('esbuild');
    const b = await build({ entryPoints: ['src/core/det-math.ts'], bundle: true, format: 'iife', globalName: '__det', write: false });
    pageScript = b.outputFiles[0].text;
  }
  const node = evaluateAll(N, nodeImpl);
  const browser = await launchBrowser();
  try {
    const page = await browser.context.newPage();
    await page.goto('about:blank');
    // tsx compiles with keepNames: the function's source calls esbuild's __name helper.
    await page.evaluate(() => { (globalThis as any).__name = (f: unknown) => f; });
    if (pageScript) await page.addScriptTag({ content: pageScript });
    const version = await page.evaluate(() => navigator.userAgent);
    const remote = await page.evaluate(
      ([src, n, det]) => {
        // eslint-disable-next-line no-new-func
        const f = new Function(`return (${src})`)() as typeof evaluateAll;
        return f(n as number, det ? (window as any).__det : Math);
      },
      [evaluateAll.toString(), N, useDet] as const,
    ) as Record<string, number[]>;
    console.log(`${useDet ? 'det-math' : 'Math'}: Node ${process.version} (V8 ${process.versions.v8}) vs ${version.match(/Chrome\/\S+/)?.[0]}; ${N} arguments per row`);
    const buf = new Float64Array(2);
    const bits = new BigUint64Array(buf.buffer);
    for (const label of Object.keys(node)) {
      const a = node[label], b = remote[label];
      let diff = 0, maxUlp = 0n;
      for (let i = 0; i < a.length; i++) {
        if (Object.is(a[i], b[i])) continue;
        diff++;
        buf[0] = a[i]; buf[1] = b[i];
        const d = bits[0] > bits[1] ? bits[0] - bits[1] : bits[1] - bits[0];
        if (d > maxUlp) maxUlp = d;
      }
      console.log(`${label.padEnd(24)} ${String(diff).padStart(7)} differ (${(100 * diff / a.length).toFixed(2)}%)${diff ? `, max ${maxUlp} ulp` : ''}`);
    }
  } finally {
    await browser.close();
  }
}

await main();
