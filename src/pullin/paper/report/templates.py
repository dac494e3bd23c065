"""The report's style, script and nbconvert page template."""

CSS = """
:root { --fg: #1d1d1f; --muted: #5b616b; --line: #d8dce3; --bg-code: #f6f8fa; --link: #1f5fbf; }
* { box-sizing: border-box; }
body { margin: 0; color: var(--fg); background: #fff; line-height: 1.5;
  font: 16px/1.55 -apple-system, "Segoe UI", Roboto, "DejaVu Sans", Helvetica, Arial, sans-serif; }
a { color: var(--link); }
nav.top { position: sticky; top: 0; z-index: 2; background: #f9fafb;
  border-bottom: 1px solid var(--line); padding: .45rem 1rem; font-size: .9rem;
  display: flex; gap: 1.2rem; flex-wrap: wrap; align-items: center; }
nav.top .spacer { flex: 1; }
nav.top button { font: inherit; font-size: .85rem; padding: .15rem .6rem; cursor: pointer; }
main { max-width: 1180px; margin: 0 auto; padding: 1rem 1.25rem 3rem; }
header.run { color: var(--muted); font-size: .9rem; border-left: 3px solid var(--line);
  padding: .2rem .8rem; margin: 1rem 0 1.5rem; }
header.run code { font-size: .85rem; }
footer { max-width: 1180px; margin: 0 auto; padding: 1rem 1.25rem 2rem; color: var(--muted);
  font-size: .85rem; border-top: 1px solid var(--line); }
h1 { font-size: 1.6rem; line-height: 1.25; } h2 { font-size: 1.3rem; margin-top: 2.2rem; }
h3 { font-size: 1.08rem; }
code, pre { font-family: "DejaVu Sans Mono", Menlo, Consolas, monospace; font-size: .86rem; }
pre { background: var(--bg-code); padding: .6rem .8rem; overflow-x: auto; border-radius: 4px; }
table { border-collapse: collapse; margin: .8rem 0; font-size: .9rem; }
th, td { border: 1px solid var(--line); padding: .3rem .55rem; vertical-align: top;
  text-align: left; }
th { background: #f3f5f8; }
.scroll { overflow-x: auto; max-height: 28rem; overflow-y: auto; }
.pullin-table table { font-size: .8rem; } .pullin-table td { white-space: nowrap; }
.note { color: var(--muted); font-size: .85rem; margin: .3rem 0; }
figure.pullin-figure { margin: 1rem 0; }
figure.pullin-figure img, .jp-RenderedImage img { max-width: 100%; height: auto; }
figcaption { color: var(--muted); font-size: .8rem; }
.jp-Cell { margin: .4rem 0; }
.jp-OutputArea-output pre { background: #fbfbfc; border-left: 3px solid var(--line);
  border-radius: 0; }
.jp-OutputArea-output[data-mime-type="application/vnd.jupyter.stderr"] pre { background: #fff5f5; }
details.code > summary, details.pullin-table > summary { cursor: pointer; color: var(--muted);
  font-size: .82rem; user-select: none; }
details.code { margin: .2rem 0; }
details.code .highlight pre { margin: .3rem 0; }
.sections { list-style: none; padding: 0; }
.sections li { border: 1px solid var(--line); border-radius: 6px; padding: .7rem 1rem;
  margin: .8rem 0; }
.sections h3 { margin: 0 0 .3rem; }
.sections .finding { margin: .2rem 0; font-weight: 500; }
.sections .reproduces, .sections .outputs { margin: .2rem 0; color: var(--muted);
  font-size: .9rem; }
.missing { color: #a33; }
a.anchor-link { visibility: hidden; text-decoration: none; margin-left: .3em;
  color: var(--muted); }
h1:hover > a.anchor-link, h2:hover > a.anchor-link, h3:hover > a.anchor-link {
  visibility: visible; }
"""

TOGGLE_JS = """
(function () {
  var button = document.getElementById("toggle-code");
  if (!button) { return; }
  button.addEventListener("click", function () {
    var blocks = document.querySelectorAll("details.code");
    var open = button.getAttribute("aria-pressed") !== "true";
    for (var i = 0; i < blocks.length; i++) { blocks[i].open = open; }
    button.setAttribute("aria-pressed", open ? "true" : "false");
    button.textContent = open ? "hide code" : "show code";
  });
})();
"""

PAGE_TEMPLATE = """{%- extends 'base.html.j2' -%}
{%- block header -%}
<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>{{ resources.pullin.title | e }}</title>
{% for css in resources.inlining.css -%}
<style>{{ css }}</style>
{% endfor -%}
<style>{{ resources.pullin.css }}</style>
</head>
{%- endblock header -%}
{%- block body_header -%}
<body>
{{ resources.pullin.nav }}
<main>
{{ resources.pullin.run }}
{%- endblock body_header -%}
{% block input_group -%}
<details class="code">
{%- if 'injected-parameters' in cell.metadata.get('tags', []) %}
<summary>parameters of this run (papermill)</summary>
{%- else %}
<summary>code</summary>
{%- endif %}
{{ super() }}
</details>
{%- endblock input_group %}
{% block body_footer %}
</main>
{{ resources.pullin.footer }}
<script>{{ resources.pullin.js }}</script>
</body>
{% endblock body_footer %}
{% block footer %}
</html>
{% endblock footer %}
"""
