// The book's code blocks and wide tables scroll sideways: each gets a tab stop, so a keyboard
// user can scroll it too (axe-core's scrollable-region-focusable).
for (const el of document.querySelectorAll('main pre > code, main .table-wrapper')) {
  if (el.scrollWidth > el.clientWidth && !el.hasAttribute('tabindex')) el.setAttribute('tabindex', '0');
}

// mdBook's sidebar toggle is a <label> for a hidden checkbox, carrying aria-label,
// aria-controls and aria-expanded, which a <label> may not have (axe-core's aria-allowed-attr
// and aria-prohibited-attr), and a keyboard cannot reach it. It becomes a real <button> with
// the same id, look and name: a click turns the checkbox (mdBook's own handler on its `change`
// shows or hides the sidebar) and the button states whether the sidebar is open.
{
  const label = document.getElementById('mdbook-sidebar-toggle');
  const box = document.getElementById('mdbook-sidebar-toggle-anchor');
  const sidebar = document.getElementById('mdbook-sidebar');
  if (label instanceof HTMLLabelElement && box instanceof HTMLInputElement && sidebar) {
    const button = document.createElement('button');
    button.type = 'button';
    for (const name of ['id', 'class', 'title', 'aria-label', 'aria-controls']) {
      const value = label.getAttribute(name);
      if (value !== null) button.setAttribute(name, value);
    }
    button.replaceChildren(...label.childNodes);
    const state = () => button.setAttribute('aria-expanded', String(box.checked));
    button.addEventListener('click', () => {
      // As mdBook's label click does: the sidebar displayed before it slides in.
      if (!box.checked) {
        sidebar.style.display = '';
        void sidebar.offsetHeight;
      }
      box.checked = !box.checked;
      box.dispatchEvent(new Event('change'));
    });
    box.addEventListener('change', state);
    state();
    label.replaceWith(button);
  }
  // The menu bar (the book's title and its buttons) is the page's header: a banner landmark,
  // so that no content sits outside a landmark (axe-core's region); the search form a search one.
  document.getElementById('mdbook-menu-bar')?.setAttribute('role', 'banner');
  document.getElementById('mdbook-search-wrapper')?.setAttribute('role', 'search');
}
