// Validates every object of a rendered manifest stream (stdin, multi-document YAML) against the
// Kubernetes schema of its apiVersion and kind, offline, in two passes:
//  1. kubernetes-models' validators (the OpenAPI schema compiled with ajv; the Prometheus
//     operator's CRDs from @kubernetes-models/prometheus-operator): types, required fields, enums,
//     formats. They let unknown fields through, so:
//  2. every object as a TypeScript object literal typed with the same package's interface, checked
//     by tsc: an unknown (e.g. misspelt) field anywhere is an excess-property error.
// A kind without a schema here is an error too. Prints one line per object; exit 1 on any error.
import fs from "fs";
import path from "path";
import { execFileSync } from "child_process";
import { fileURLToPath } from "url";
import YAML from "yaml";

const schemas = {
  "v1/ConfigMap": "kubernetes-models/v1",
  "v1/Secret": "kubernetes-models/v1",
  "v1/Service": "kubernetes-models/v1",
  "apps/v1/Deployment": "kubernetes-models/apps/v1",
  "autoscaling/v2/HorizontalPodAutoscaler": "kubernetes-models/autoscaling/v2",
  "policy/v1/PodDisruptionBudget": "kubernetes-models/policy/v1",
  "networking.k8s.io/v1/NetworkPolicy": "kubernetes-models/networking.k8s.io/v1",
  "monitoring.coreos.com/v1/ServiceMonitor": "@kubernetes-models/prometheus-operator/monitoring.coreos.com/v1",
};

const docs = YAML.parseAllDocuments(fs.readFileSync(0, "utf8"))
  .map((d) => d.toJSON())
  .filter((d) => d);
let errors = 0;
for (const doc of docs) {
  const key = `${doc.apiVersion}/${doc.kind}`;
  const what = `${doc.kind}/${doc.metadata && doc.metadata.name}`;
  if (!schemas[key]) {
    console.log(`${what}: no schema for ${key}`);
    errors++;
    continue;
  }
  const Model = (await import(schemas[key]))[doc.kind];
  try {
    new Model(doc).validate();
    console.log(`${what}: valid`);
  } catch (e) {
    console.log(`${what}: INVALID: ${e.message.split("\n").slice(0, 3).join(" ")}`);
    errors++;
  }
}
// Pass 2: unknown fields.
const here = path.dirname(fileURLToPath(import.meta.url));
// Beside node_modules, so that the package's types resolve.
const dir = fs.mkdtempSync(path.join(here, ".check-"));
let imports = "", objects = "";
docs.forEach((doc, i) => {
  const key = `${doc.apiVersion}/${doc.kind}`;
  if (!schemas[key]) return;
  imports += `import type { I${doc.kind} as T${i} } from "${schemas[key]}/${doc.kind}";\n`;
  objects += `export const o${i}: T${i} = ${JSON.stringify(doc, null, 2)};\n`;
});
const ts = imports + objects;
fs.writeFileSync(path.join(dir, "manifests.mts"), ts);
try {
  execFileSync(path.join(here, "node_modules/.bin/tsc"),
    ["--noEmit", "--strict", "--target", "es2020", "--module", "nodenext",
     "--moduleResolution", "nodenext", "--typeRoots", "/nonexistent", path.join(dir, "manifests.mts")],
    { cwd: here, stdio: "pipe" });
  console.log("no unknown fields");
} catch (e) {
  const lines = e.stdout.toString().split("\n").filter((l) => l.includes("error TS"));
  for (const l of lines) {
    const m = /manifests\.mts\((\d+),/.exec(l);
    const line = m ? Number(m[1]) : 0;
    // The object the error is in: the last `export const oN` at or before that line.
    const before = ts.split("\n").slice(0, line).reverse().find((t) => t.startsWith("export const o"));
    const i = before ? Number(/o(\d+)/.exec(before)[1]) : -1;
    const what = i >= 0 ? `${docs[i].kind}/${docs[i].metadata.name}` : "?";
    console.log(`${what}: INVALID: ${l.replace(/^.*error TS\d+: /, "")}`);
    errors++;
  }
  if (lines.length === 0) {
    console.log(`tsc failed: ${e.stdout}${e.stderr}`);
    errors++;
  }
}
fs.rmSync(dir, { recursive: true, force: true });
console.log(`${docs.length} objects, ${errors} errors`);
process.exit(errors === 0 && docs.length > 0 ? 0 : 1);
