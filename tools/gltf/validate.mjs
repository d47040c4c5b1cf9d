// Validate glTF files with the Khronos glTF validator.
// Usage: node validate.mjs FILE...  Prints one JSON report per file on stdout:
// {"file": ..., "errors": n, "warnings": n, "infos": n, "hints": n, "messages": [{"code", "severity", "message", "pointer"}]}
import { readFile } from "node:fs/promises";
import validator from "gltf-validator";

const SEVERITY = ["error", "warning", "info", "hint"];

for (const file of process.argv.slice(2)) {
  const report = await validator.validateBytes(new Uint8Array(await readFile(file)), {
    uri: file,
    maxIssues: 0,
    externalResourceFunction: () => Promise.reject(new Error("no external resources expected")),
  });
  const issues = report.issues;
  console.log(JSON.stringify({
    file,
    errors: issues.numErrors,
    warnings: issues.numWarnings,
    infos: issues.numInfos,
    hints: issues.numHints,
    messages: issues.messages.map((m) => ({
      code: m.code, severity: SEVERITY[m.severity], message: m.message, pointer: m.pointer,
    })),
  }));
}
