// The book's code blocks and wide tables scroll sideways: each gets a tab stop, so a keyboard
// user can scroll it too (axe-core's scrollable-region-focusable).
for (const el of document.querySelectorAll('main pre > code, main .table-wrapper')) {
  if (el.scrollWidth > el.clientWidth && !el.hasAttribute('tabindex')) el.setAttribute('tabindex', '0');
}
