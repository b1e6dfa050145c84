/* Python's spelling of values and errors, for the ports: tcb.js's messages are TCBSpline's
 * word for word, and export.js writes numbers as Python's repr does, so both need a float's
 * shortest repr, a value's type name and repr, and the error kinds Python raises.
 *
 * Classic script, no dependencies: window.tcbviz.repr (or module.exports under node, where
 * tcb.js requires it).
 */
(function (root) {
  "use strict";

  function TCBError(kind, message) {
    this.name = kind; // "ValueError" or "TypeError", as Python raises
    this.message = message;
  }
  TCBError.prototype = Object.create(Error.prototype);

  /* Python's repr of a float: shortest round-trip digits, exponent below 1e-4 and from 1e16. */
  function pyFloat(x) {
    if (Number.isNaN(x)) return "nan";
    if (x === Infinity) return "inf";
    if (x === -Infinity) return "-inf";
    if (x === 0) return Object.is(x, -0) ? "-0.0" : "0.0";
    var e = x.toExponential(); // shortest digits, e.g. "1.5e-7"
    var parts = e.split("e");
    var mantissa = parts[0], exponent = parseInt(parts[1], 10);
    var sign = mantissa[0] === "-" ? "-" : "";
    var digits = mantissa.replace("-", "").replace(".", "");
    if (exponent < -4 || exponent >= 16) {
      var m = digits.length > 1 ? digits[0] + "." + digits.slice(1) : digits;
      var es = (exponent < 0 ? "-" : "+") + (Math.abs(exponent) < 10 ? "0" : "") + Math.abs(exponent);
      return sign + m + "e" + es;
    }
    var s;
    if (exponent >= 0) {
      if (digits.length <= exponent + 1) {
        s = digits + "0".repeat(exponent + 1 - digits.length) + ".0";
      } else {
        s = digits.slice(0, exponent + 1) + "." + digits.slice(exponent + 1);
      }
    } else {
      s = "0." + "0".repeat(-exponent - 1) + digits;
    }
    return sign + s;
  }

  /* Python's %.3g: three significant digits, trailing zeros dropped, exponent of 2+ digits. */
  function pyG3(x) {
    if (!Number.isFinite(x)) return pyFloat(x);
    if (x === 0) return Object.is(x, -0) ? "-0" : "0";
    var parts = x.toExponential(2).split("e"), exponent = parseInt(parts[1], 10);
    var strip = function (m) { return m.indexOf(".") < 0 ? m : m.replace(/0+$/, "").replace(/\.$/, ""); };
    if (exponent < -4 || exponent >= 3) {
      return strip(parts[0]) + "e" + (exponent < 0 ? "-" : "+") + (Math.abs(exponent) < 10 ? "0" : "") + Math.abs(exponent);
    }
    return strip(x.toFixed(2 - exponent));
  }

  /* The Python type name and repr of a value that came from JSON (an integral number is an
   * int there, as json.loads reads "3"). */
  function pyType(v) {
    if (v === null || v === undefined) return "NoneType";
    if (typeof v === "number") return Number.isInteger(v) && Math.abs(v) < 1e16 ? "int" : "float";
    if (Array.isArray(v)) return "list";
    return { string: "str", boolean: "bool", object: "dict" }[typeof v] || typeof v;
  }

  // what Python's str.isprintable refuses (other than the space): repr escapes it
  var UNPRINTABLE = /[\p{Cc}\p{Cf}\p{Cs}\p{Co}\p{Cn}\p{Zl}\p{Zp}\p{Zs}]/u;

  function hexEscape(ch) {
    var code = ch.codePointAt(0), hex = code.toString(16);
    if (code < 0x100) return "\\x" + ("0" + hex).slice(-2);
    if (code < 0x10000) return "\\u" + ("000" + hex).slice(-4);
    return "\\U" + ("0000000" + hex).slice(-8);
  }

  function pyStr(s) { // repr of a str: single quotes unless it holds one and no double quote
    var quote = s.indexOf("'") >= 0 && s.indexOf('"') < 0 ? '"' : "'";
    var body = "";
    for (var ch of s) {
      if (ch === "\\") body += "\\\\";
      else if (ch === "\n") body += "\\n";
      else if (ch === "\r") body += "\\r";
      else if (ch === "\t") body += "\\t";
      else if (ch === "'" && quote === "'") body += "\\'";
      else if (ch !== " " && UNPRINTABLE.test(ch)) body += hexEscape(ch);
      else body += ch;
    }
    return quote + body + quote;
  }

  function pyRepr(v) {
    if (v === null || v === undefined) return "None";
    if (typeof v === "boolean") return v ? "True" : "False";
    if (typeof v === "string") return pyStr(v);
    if (typeof v === "number") return pyType(v) === "int" ? String(v) : pyFloat(v);
    if (Array.isArray(v)) return "[" + v.map(pyRepr).join(", ") + "]";
    return "{" + Object.keys(v).map(function (k) { return pyStr(k) + ": " + pyRepr(v[k]); }).join(", ") + "}";
  }

  var api = { TCBError: TCBError, pyFloat: pyFloat, pyG3: pyG3, pyType: pyType, pyStr: pyStr, pyRepr: pyRepr };
  if (typeof module !== "undefined" && module.exports) module.exports = api;
  else (root.tcbviz = root.tcbviz || {}).repr = api;
})(globalThis);
