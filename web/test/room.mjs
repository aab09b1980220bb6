// The room's web build in a real browser: opens the page in the system's
// headless Chromium (through the DevTools protocol, with Playwright), focuses
// the canvas (as a click or Tab gives it the keyboard), waits for the picture
// to settle, presses keys 2 (the point light) and 5 (diffuse), then H
// (shadows), then I (colour-index lighting), and fails unless the picture
// changed each time, nothing reached the console as an error and the
// palette held every material's ramp. It also measures the mean interval of
// animation frames (the room renders one frame per interval).
//
// On the CPU's renderers (SwiftShader) a frame of the room takes seconds, so
// nothing here waits on one frame with a fixed timeout: screenshots are of
// the page's region of the canvas (no wait for the element to be "stable",
// which takes two animation frames within Playwright's timeout), and the
// picture counts as settled only when it stays the same over more than two
// frame intervals.
//
//   node web/test/room.mjs http://127.0.0.1:8000/ OUT_DIR
//   DISPLAY=:99 ROOM_BACKEND=webgpu node web/test/room.mjs URL OUT_DIR
//   ROOM_VIEWPORT=640x360 node web/test/room.mjs URL OUT_DIR   # default 1280x720
//
// Writes OUT_DIR/before.png, after.png, no_shadows.png and color_index.png.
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
  // The native room's window size by default, so that frame times compare;
  // ROOM_VIEWPORT=WxH for another (CI's check takes 640x360: SwiftShader's
  // frames, most of the test's time, a quarter as long).
  const [width, height] = (process.env.ROOM_VIEWPORT ?? "1280x720").split("x").map(Number);
  if (!(width > 0 && height > 0)) throw new Error(`ROOM_VIEWPORT: not WIDTHxHEIGHT`);
  const page = await browser.newPage({ viewport: { width, height } });
  // Bevy logs through `console.log` with the level in the text (`%cERROR%c`).
  page.on("console", (m) => {
    if (m.type() === "error" || /%cERROR%c|panicked/.test(m.text())) {
      errors.push(`console: ${m.text().slice(0, 400)}`);
    }
    // The palette must hold every material's colour ramp, as the native
    // room's does (WebGL2's uniform palette once held 1023 entries, and 13
    // of the room's 28 materials fell back to the grey ramp).
    if (/palette has no room/.test(m.text())) {
      errors.push(`palette: ${m.text().slice(0, 400)}`);
    }
  });
  page.on("pageerror", (e) => errors.push(`page: ${e.message}`));
  await page.goto(url);
  const canvas = page.locator("#room");
  // The canvas fills the viewport (web/index.html); its region of the page.
  const viewport = page.viewportSize();
  const region = { x: 0, y: 0, width: viewport.width, height: viewport.height };
  const shot = () => page.screenshot({ clip: region, timeout: 120_000 });

  // The mean interval of up to `frames` animation frames, measured for at
  // most `limitMs`, in ms; the first interval is left out (it may hold the
  // end of a long frame begun before).
  const frameInterval = (frames, limitMs) =>
    page.evaluate(
      ([frames, limitMs]) =>
        new Promise((resolve) => {
          const times = [];
          const step = (t) => {
            times.push(t);
            const n = times.length - 2;
            if (n >= frames || (n >= 1 && t - times[1] > limitMs)) {
              resolve((times[times.length - 1] - times[1]) / n);
            } else {
              requestAnimationFrame(step);
            }
          };
          requestAnimationFrame(step);
        }),
      [frames, limitMs],
    );

  // The picture once two screenshots `gap` ms apart are equal (loading,
  // shader compilation and the first frames are over), within `limit` ms.
  let gap = 2000;
  async function settled(limit) {
    const start = Date.now();
    let last = await shot();
    while (Date.now() - start < limit) {
      await page.waitForTimeout(gap);
      const now = await shot();
      if (now.equals(last)) return now;
      last = now;
    }
    throw new Error(`the picture did not settle in ${limit / 1000} s`);
  }

  // The keyboard goes to the focused canvas (a click would also select the
  // object under it). Focused first: the page's hint changes with the focus,
  // and the pictures compared below must differ by the room alone.
  await canvas.focus();
  await settled(240_000);
  const frameMs = await frameInterval(30, 30_000);
  console.log(`room.mjs: frame interval ${frameMs.toFixed(1)} ms`);
  // Equal over more than two frames, so that a still picture is not one
  // long frame.
  gap = Math.max(2000, Math.ceil(2.5 * frameMs));
  const before = await settled(240_000);
  writeFileSync(`${out}/before.png`, before);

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

  // I: colour-index lighting, every material through its own ramp.
  await page.keyboard.press("i");
  await page.waitForTimeout(500);
  const indexed = await settled(120_000);
  writeFileSync(`${out}/color_index.png`, indexed);
  if (indexed.equals(unshadowed)) {
    console.error("room.mjs: FAIL: pressing I did not change the picture");
    failed = true;
  } else {
    console.log("room.mjs: key I changed the picture");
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
