"""Reports of a check (and of a validation run and a campaign) as Markdown or LaTeX.

:mod:`certify.report.model` gathers the content (plain data, user text kept raw);
:mod:`certify.report.render` fills the jinja2 templates of ``templates/``, escaping every value
that is not explicitly trusted (:mod:`certify.report.escape`).
"""
