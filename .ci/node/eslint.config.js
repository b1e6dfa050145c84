// ESLint for tcbviz's JavaScript: the explorer and its ports (classic browser scripts that also
// load under node), the JavaScript conformance harness, its test tools and the node unit tests. Run from the
// repository's root: .ci/node/node_modules/.bin/eslint --config .ci/node/eslint.config.js
"use strict";
const js = require("@eslint/js");
const globals = require("globals");

const strict = {
  "no-implicit-globals": "error", // one namespace: every script reaches the others through window.tcbviz
  "no-undef": "error",
  "no-unused-vars": ["error", { args: "none", caughtErrors: "none" }],
  "no-var": "off", // classic scripts, as old browsers and file:// pages run them
  strict: ["error", "function"],
  eqeqeq: ["error", "always"],
};

module.exports = [
  { ignores: ["**/node_modules/**", "docs/_build/**"] },
  {
    files: ["tcbviz/site/explorer/*.js"],
    ...js.configs.recommended,
    languageOptions: {
      ecmaVersion: 2020,
      sourceType: "script",
      globals: { ...globals.browser, module: "readonly", require: "readonly" },
    },
    rules: { ...js.configs.recommended.rules, ...strict },
  },
  {
    files: ["tcbviz/conformance/run_vectors.js", "tests/site/js/*.js", "tests/conformance/js/*.js", ".ci/node/*.js"],
    ...js.configs.recommended,
    languageOptions: { ecmaVersion: 2022, sourceType: "commonjs", globals: { ...globals.node } },
    rules: { ...js.configs.recommended.rules, ...strict, "no-var": "error", strict: ["error", "global"] },
  },
];
