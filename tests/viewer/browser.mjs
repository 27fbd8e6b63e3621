// Opens one page in Debian's chromium, headless, with WebGL on SwiftShader (the
// machine has no GPU; Rerun's WebGPU path panics in software), and takes screenshots
// when asked. Driven by tests/python/test_viewer.py over stdin/stdout, one command a line:
//
//   node browser.mjs URL WIDTH HEIGHT
//   < shot /path/to/file.png      > ok
//   < quit
//
// The browser runs as root in a closed network: no sandbox, no background networking,
// a fresh profile.
import { chromium } from "playwright-core";
import { mkdtempSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { createInterface } from "node:readline";

const [url, width, height] = process.argv.slice(2);
if (!url) {
  console.error("usage: node browser.mjs URL [WIDTH HEIGHT]");
  process.exit(2);
}
const executablePath = process.env.CHROMIUM || "/usr/bin/chromium";
const profile = mkdtempSync(join(tmpdir(), "webdyn-chromium-"));

const context = await chromium.launchPersistentContext(profile, {
  executablePath,
  headless: true,
  viewport: { width: Number(width || 1600), height: Number(height || 900) },
  deviceScaleFactor: 1,
  args: [
    "--no-sandbox",
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
    "--ignore-gpu-blocklist",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
    "--disable-quic",
  ],
});
const page = context.pages()[0] || (await context.newPage());
page.on("console", (m) => {
  if (m.type() === "error") console.error(`console: ${m.text()}`);
});
page.on("pageerror", (e) => console.error(`page error: ${e.message}`));
await page.goto(url, { waitUntil: "load", timeout: 60000 });
console.log("loaded");

const lines = createInterface({ input: process.stdin });
for await (const line of lines) {
  const [command, ...rest] = line.trim().split(" ");
  if (command === "shot") {
    await page.screenshot({ path: rest.join(" "), timeout: 60000 });
    console.log("ok");
  } else if (command === "quit") {
    break;
  }
}
// Closing a page that runs the viewer can hang: give it 5 s, then leave.
await Promise.race([context.close(), new Promise((r) => setTimeout(r, 5000))]);
rmSync(profile, { recursive: true, force: true });
process.exit(0);
