// A CSV reader for cotrack's outputs (docs/outputs.md): a header line, then rows of numbers
// (and, in compare's curves.csv, a law name). It parses the body a chunk at a time, so a
// record of 10^6 rows is never held as one string, and keeps each column in a growing
// Float64Array (numbers) or an Array (a column whose first value is not a number).

class Column {
  constructor(name) {
    this.name = name;
    this.numeric = null; // decided by the first value
    this.values = null;
    this.length = 0;
  }
  push(text) {
    if (this.numeric === null) {
      this.numeric = text !== '' && !Number.isNaN(Number(text));
      this.values = this.numeric ? new Float64Array(1024) : [];
    }
    if (this.numeric) {
      if (this.length === this.values.length) {
        const grown = new Float64Array(this.values.length * 2);
        grown.set(this.values);
        this.values = grown;
      }
      this.values[this.length++] = text === '' ? NaN : Number(text);
    } else {
      this.values.push(text);
      this.length++;
    }
  }
  finish() {
    if (this.numeric) return this.values.subarray(0, this.length);
    return this.values ?? [];
  }
}

/** Parses CSV text lines into columns; feed() takes any chunk boundaries. */
export class CsvParser {
  constructor() {
    this.header = null;
    this.columns = [];
    this.rest = '';
    this.line = 0;
  }
  feed(chunk) {
    const text = this.rest + chunk;
    let start = 0;
    for (;;) {
      const end = text.indexOf('\n', start);
      if (end < 0) break;
      this.#row(text.substring(start, end));
      start = end + 1;
    }
    this.rest = text.substring(start);
  }
  #row(line) {
    this.line++;
    if (line.endsWith('\r')) line = line.slice(0, -1);
    if (line === '') return;
    const fields = line.split(',');
    if (this.header === null) {
      this.header = fields;
      this.columns = fields.map((f) => new Column(f));
      return;
    }
    if (fields.length !== this.columns.length)
      throw new Error(`line ${this.line}: ${fields.length} fields, the header has ${this.columns.length}`);
    for (let i = 0; i < fields.length; i++) this.columns[i].push(fields[i]);
  }
  /** {header, rows, col: {name: Float64Array | string[]}} */
  finish() {
    if (this.rest !== '') this.#row(this.rest);
    this.rest = '';
    const col = {};
    for (const c of this.columns) col[c.name] = c.finish();
    return { header: this.header ?? [], rows: this.columns.length ? this.columns[0].length : 0, col };
  }
}

/**
 * Fetches a CSV file and parses it a megabyte at a time. (The whole body is awaited first:
 * a body read through its stream reader was at times reported aborted by Chromium after its
 * last byte, a false alarm the browser test would count.)
 */
export async function fetchCsv(url) {
  const response = await fetch(url);
  if (!response.ok) throw new Error(`${url}: HTTP ${response.status}`);
  const bytes = new Uint8Array(await response.arrayBuffer());
  const parser = new CsvParser();
  const decoder = new TextDecoder();
  const chunk = 1 << 20;
  try {
    for (let i = 0; i < bytes.length; i += chunk)
      parser.feed(decoder.decode(bytes.subarray(i, Math.min(i + chunk, bytes.length)), { stream: true }));
    parser.feed(decoder.decode());
    return parser.finish();
  } catch (e) {
    throw new Error(`${url}: ${e.message}`);
  }
}
