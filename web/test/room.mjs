// The room's web build in a real browser: opens the page in the system's
// headless Chromium (through the DevTools protocol, with Playwright), waits
// for the picture to settle, focuses the canvas (as a click or Tab gives it
// the keyboard), presses keys 2 (the point light) and 5 (diffuse), then H
// (shadows), and fails
// unless the picture changed and nothing reached the console as an error.
// It also measures the mean interval of animation frames (the room renders
// one frame per interval).
//
//   node web/test/room.mjs http://127.0.0.1:8000/ OUT_DIR
//   DISPLAY=:99 ROOM_BACKEND=webgpu node web/test/room.mjs URL OUT_DIR
//
// Writes OUT_DIR/before.png and OUT_DIR/after.png.
import { chromium } from "playwright-core";
import { mkdirSync, writeFileSync } from "node:fs";

const [url, out = "."] = process.argv.slice(2);
if (!url) {
  console.error("usage: node web/test/room.mjs URL [OUT_DIR]");
  process.exit(2);
}
mkdirSync(out, { recursive: true });

// `ROOM_BACKEND=webgpu`: the WebGPU build. Headless Chromium loses its
// WebGPU device within seconds ("A valid external Instance reference no
// longer exists", for a plain Bevy scene too); a headed Chromium on an X
// display (Xvfb) with Vulkan on SwiftShader keeps it, so that build runs
// headed and needs DISPLAY.
const webgpu = process.env.ROOM_BACKEND === "webgpu";
const backendArgs = webgpu
  ? [
      "--enable-unsafe-webgpu",
      "--enable-features=Vulkan",
      "--use-vulkan=swiftshader",
      "--use-webgpu-adapter=swiftshader",
      "--use-angle=vulkan",
      "--disable-vulkan-surface",
      "--ozone-platform=x11",
      "--disable-gpu-watchdog",
      "--disable-dev-shm-usage",
    ]
  : [
      // WebGL2 on the CPU: ANGLE on SwiftShader.
      "--use-angle=swiftshader",
      "--enable-unsafe-swiftshader",
      "--ignore-gpu-blocklist",
    ];
const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM ?? "/usr/bin/chromium",
  headless: !webgpu,
  args: [
    "--no-sandbox",
    ...backendArgs,
    // No connection attempts to the outside (this machine has no network).
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
  ],
});
const errors = [];
let failed = false;
try {
  // The native room's window size, so that frame times compare.
  const page = await browser.newPage({ viewport: { width: 1280, height: 720 } });
  // Bevy logs through `console.log` with the level in the text (`%cERROR%c`).
  page.on("console", (m) => {
    if (m.type() === "error" || /%cERROR%c|panicked/.test(m.text())) {
      errors.push(`console: ${m.text().slice(0, 400)}`);
    }
  });
  page.on("pageerror", (e) => errors.push(`page: ${e.message}`));
  await page.goto(url);
  const canvas = page.locator("#room");

  // The picture once two screenshots two seconds apart are equal (loading,
  // shader compilation and the first frames are over), within `limit` ms.
  async function settled(limit) {
    const start = Date.now();
    let last = await canvas.screenshot();
    while (Date.now() - start < limit) {
      await page.waitForTimeout(2000);
      const now = await canvas.screenshot();
      if (now.equals(last)) return now;
      last = now;
    }
    throw new Error(`the picture did not settle in ${limit / 1000} s`);
  }

  const before = await settled(240_000);
  writeFileSync(`${out}/before.png`, before);
  // The mean interval of 60 animation frames.
  const frameMs = await page.evaluate(
    () =>
      new Promise((resolve) => {
        const times = [];
        const step = (t) => {
          times.push(t);
          if (times.length === 61) resolve((times[60] - times[0]) / 60);
          else requestAnimationFrame(step);
        };
        requestAnimationFrame(step);
      }),
  );
  console.log(`room.mjs: frame interval ${frameMs.toFixed(1)} ms (mean of 60)`);

  // The keyboard goes to the focused canvas (a click would also select the
  // object under it).
  await canvas.focus();
  for (const key of ["2", "5"]) {
    await page.keyboard.press(key);
    await page.waitForTimeout(500);
  }
  const after = await settled(120_000);
  writeFileSync(`${out}/after.png`, after);
  if (after.equals(before)) {
    console.error("room.mjs: FAIL: pressing 2 and 5 did not change the picture");
    failed = true;
  } else {
    console.log("room.mjs: keys 2 and 5 changed the picture");
  }

  // H: the shadows go (the sun's through the window, WebGL2's one shadowed
  // directional light, and the bulb's).
  await page.keyboard.press("h");
  await page.waitForTimeout(500);
  const unshadowed = await settled(120_000);
  writeFileSync(`${out}/no_shadows.png`, unshadowed);
  if (unshadowed.equals(after)) {
    console.error("room.mjs: FAIL: pressing H did not change the picture");
    failed = true;
  } else {
    console.log("room.mjs: key H changed the picture");
  }
} catch (e) {
  console.error(`room.mjs: FAIL: ${e.message}`);
  failed = true;
} finally {
  await browser.close();
}
if (errors.length > 0) {
  console.error("room.mjs: FAIL: errors reached the browser:\n  " + errors.join("\n  "));
  failed = true;
}
process.exit(failed ? 1 : 0);
