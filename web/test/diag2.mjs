import { chromium } from "playwright-core";
const browser = await chromium.launch({ executablePath: "/usr/bin/chromium", headless: true,
  args: ["--no-sandbox","--use-angle=swiftshader","--enable-unsafe-swiftshader","--ignore-gpu-blocklist","--disable-background-networking","--disable-component-update","--disable-sync","--no-first-run"]});
const vw = Number(process.argv[3] ?? 1280), vh = Math.round(vw * 9 / 16);
const page = await browser.newPage({ viewport: { width: vw, height: vh } });
await page.goto(process.argv[2]);
const rafs = async (n) => page.evaluate((n) => new Promise((resolve) => { const times = []; const step = (t) => { times.push(t); if (times.length === n + 2) resolve((times[n+1] - times[1]) / n); else requestAnimationFrame(step); }; requestAnimationFrame(step); }), n);
await page.waitForTimeout(30000);
await page.locator("#room").focus();
console.log(`${vw}x${vh} shadows on: ${(await rafs(8)).toFixed(0)} ms`);
for (const k of process.argv.slice(4)) { await page.keyboard.press(k); await page.waitForTimeout(4000);
console.log(`after ${k}: ${(await rafs(8)).toFixed(0)} ms`); }
await browser.close();
