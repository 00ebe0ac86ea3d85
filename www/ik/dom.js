// Building DOM as text: `h()` makes an element whose children are nodes or text nodes, so no
// value (attribute, URL parameter, file, error message) is ever parsed as markup. Every module
// that builds part of the shadow DOM imports it from here (panel.js re-exports it).

/** `h('label', { className: 'check' }, 'text', child)`: properties are assigned, children appended as nodes or text. */
export function h(tag, props = {}, ...children) {
  const el = document.createElement(tag);
  for (const [k, v] of Object.entries(props)) {
    if (k === 'attrs') for (const [a, av] of Object.entries(v)) el.setAttribute(a, av);
    else el[k] = v;
  }
  el.append(...children.filter((c) => c !== null && c !== undefined));
  return el;
}
