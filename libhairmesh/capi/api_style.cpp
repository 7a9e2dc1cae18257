// SPDX-License-Identifier: Apache-2.0
// C API: style documents (style.hpp) parsed from JSON, applied to strands or grown from.
#include "capi/handles.hpp"

#include <hairmesh/style.hpp>

using namespace hairmesh;
using namespace hairmesh::capi;

struct HMStyleTy : hairmesh::capi::Object {
    static constexpr hairmesh::capi::Kind kKind = hairmesh::capi::Kind::Style;
    HMStyleTy(HMContextTy* c, StyleDocument d) : Object(kKind, c), doc(std::move(d)) {}
    StyleDocument doc;
};

namespace {

HMStyle wrapStyle(HMContextTy* c, StyleDocument d)
{
    // Checked once here, so a bad operation is reported where the style is made.
    if (d.kind == StyleDocument::Kind::Style) validateStyle(d.style);
    return publish(std::make_unique<HMStyleTy>(c, std::move(d)));
}

// Row `operation` of the table of styling operations.
const StyleOpInfo& operationAt(std::size_t operation, const char* what)
{
    const std::vector<StyleOpInfo>& ops = styleOperations();
    if (operation >= ops.size())
        fail(HM_ERROR_INVALID_ARGUMENT, std::string(what), ": operation ", operation,
             " is not below ", ops.size());
    return ops[operation];
}

} // namespace

extern "C" {

HM_API HMStyle hmNewStyleFromJson(HMContext context, const char* text, size_t length,
                                  const char* name)
{
    HM_CATCH_BEGIN
    Use<HMContextTy> c(context, "hmNewStyleFromJson: context");
    HM_SET_CONTEXT(c.get());
    if (!text) fail(HM_ERROR_INVALID_ARGUMENT, "hmNewStyleFromJson: text is NULL");
    if (length > (std::size_t(1) << 30))
        fail(HM_ERROR_INVALID_ARGUMENT, std::string("hmNewStyleFromJson: length "), length,
             " is absurd");
    const ReadLimits limits = c->readLimits();
    // Before the text is copied.
    if (length > limits.maxTextBytes)
        fail(HM_ERROR_PARSE, "hmNewStyleFromJson: the text is ", length,
             " bytes, more than the limit of ", limits.maxTextBytes);
    return wrapStyle(c.get(),
                     parseStyleDocument(std::string(text, length), name ? name : "style", limits));
    HM_CATCH_END
    return nullptr;
}

HM_API HMStyle hmReadStyle(HMContext context, const char* path)
{
    HM_CATCH_BEGIN
    Use<HMContextTy> c(context, "hmReadStyle: context");
    HM_SET_CONTEXT(c.get());
    needString(path, "hmReadStyle: path");
    return wrapStyle(c.get(), readStyleDocument(path, c->readLimits()));
    HM_CATCH_END
    return nullptr;
}

HM_API HMError hmRetainStyle(HMStyle style)
{
    HM_CATCH_BEGIN
    retain(style, Kind::Style, "hmRetainStyle: style");
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmReleaseStyle(HMStyle style)
{
    HM_CATCH_BEGIN
    release(style, Kind::Style, "hmReleaseStyle: style");
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmGetStyleKind(HMStyle style, HMStyleKind* kind)
{
    HM_CATCH_BEGIN
    Use<HMStyleTy> s(style, "hmGetStyleKind: style");
    HM_SET_CONTEXT(s->context);
    needPointer(kind, "hmGetStyleKind: kind");
    *kind = HMStyleKind(int(s->doc.kind));
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmApplyStyle(HMStrands strands, HMMesh mesh, HMStyle style,
                            HMProgressFunction progress, void* progressUserData)
{
    HM_CATCH_BEGIN
    Use<HMStrandsTy> s(strands, "hmApplyStyle: strands");
    HM_SET_CONTEXT(s->context);
    Use<HMMeshTy> m(mesh, "hmApplyStyle: mesh");
    Use<HMStyleTy> st(style, "hmApplyStyle: style");
    ProgressFn p = progressFn(progress, progressUserData);
    switch (st->doc.kind) {
    case StyleDocument::Kind::Style:
        applyStyle(s->strands, m->mesh, st->doc.style, p);
        break;
    case StyleDocument::Kind::Groups:
        applyGroupStyles(s->strands, m->mesh, st->doc.groups, p);
        break;
    default:
        fail(HM_ERROR_INVALID_OPERATION,
             "hmApplyStyle: a wisps or cylinders document makes new strands: use "
             "hmGrowStyledStrands");
    }
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMStrands hmGrowStyledStrands(HMMesh mesh, HMStyle style, const HMGrowArguments* defaults)
{
    HM_CATCH_BEGIN
    Use<HMMeshTy> m(mesh, "hmGrowStyledStrands: mesh");
    HM_SET_CONTEXT(m->context);
    Use<HMStyleTy> st(style, "hmGrowStyledStrands: style");
    GrowOptions g;
    if (defaults) g = growOptions(defaults, "hmGrowStyledStrands: defaults");
    return publish(
        std::make_unique<HMStrandsTy>(m->context, growWithDocument(m->mesh, st->doc, g)));
    HM_CATCH_END
    return nullptr;
}

HM_API size_t hmGetStyleOperationCount(void)
{
    HM_CATCH_BEGIN
    return styleOperations().size();
    HM_CATCH_END
    return 0;
}

HM_API HMError hmGetStyleOperationInfo(size_t operation, HMStyleOperationInfo* info)
{
    HM_CATCH_BEGIN
    needArguments(info, sizeof(HMStyleOperationInfo), "hmGetStyleOperationInfo: info");
    const StyleOpInfo& op = operationAt(operation, "hmGetStyleOperationInfo");
    info->name = op.name.c_str();
    info->fieldCount = op.fields.size();
    info->needsFrame = op.needsFrame ? 1 : 0;
    info->cuts = op.cuts ? 1 : 0;
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

HM_API HMError hmGetStyleOperationField(size_t operation, size_t field, HMStyleFieldInfo* info)
{
    HM_CATCH_BEGIN
    needArguments(info, sizeof(HMStyleFieldInfo), "hmGetStyleOperationField: info");
    const StyleOpInfo& op = operationAt(operation, "hmGetStyleOperationField");
    if (field >= op.fields.size())
        fail(HM_ERROR_INVALID_ARGUMENT, std::string("hmGetStyleOperationField: field "), field,
             " of ", op.name, " is not below ", op.fields.size());
    const StyleFieldInfo& f = op.fields[field];
    info->name = f.name.c_str();
    info->defaultValue = f.defaultValue;
    info->minimum = f.minimum;
    info->maximum = f.maximum;
    info->isInteger = f.integer ? 1 : 0;
    return HM_ERROR_NONE;
    HM_CATCH_END
    return HM_FAILED_CODE;
}

} // extern "C"
