#pragma once
// Reporting of VTK errors as Frana errors, shared by the VTK readers and writers of src/io.
// Internal to src/io (it includes VTK headers): no header outside src/io includes it.
#include <algorithm>
#include <cstring>
#include <string>
#include <string_view>

#include <fmt/format.h>
#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkErrorCode.h>
#include <vtkNew.h>
#include <vtkObject.h>

#include "core/log.hpp"

namespace frana::io::detail {

/// Catches what VTK objects report through vtkErrorMacro, instead of VTK printing it to stderr:
/// the first error becomes the reason of our exception, warnings go to the log. Must outlive the
/// objects it watches (declare it before them).
class VtkMessages {
public:
    VtkMessages() {
        callback_->SetCallback(&VtkMessages::on_event);
        callback_->SetClientData(this);
    }
    VtkMessages(const VtkMessages&) = delete;
    VtkMessages& operator=(const VtkMessages&) = delete;

    void watch(vtkObject* object) {
        object->AddObserver(vtkCommand::ErrorEvent, callback_);
        object->AddObserver(vtkCommand::WarningEvent, callback_);
    }
    [[nodiscard]] vtkCommand* callback() { return callback_; }
    [[nodiscard]] bool has_error() const { return !error_.empty(); }
    [[nodiscard]] const std::string& error() const { return error_; }

private:
    /// A VTK message reads "ERROR: In FILE, line N\nCLASS (0xADDR): TEXT": keep TEXT, one line.
    static std::string text_of(const char* message) {
        std::string_view m(message);
        if (const auto at = m.find("): "); at != std::string_view::npos) m.remove_prefix(at + 3);
        std::string text(m);
        std::replace(text.begin(), text.end(), '\n', ' ');
        while (!text.empty() && text.back() == ' ') text.pop_back();
        return text;
    }
    static void on_event(vtkObject* /*caller*/, unsigned long event, void* client, void* call) {
        auto& self = *static_cast<VtkMessages*>(client);
        const std::string text = call != nullptr ? text_of(static_cast<const char*>(call))
                                                 : std::string("unknown VTK error");
        if (event == vtkCommand::ErrorEvent) {
            if (self.error_.empty()) self.error_ = text;
        } else {
            log::warn("VTK: {}", text);
        }
    }

    vtkNew<vtkCallbackCommand> callback_;
    std::string error_;
};

/// Text for a vtkErrorCode (vtkErrorCode::GetStringFromErrorCode would need VTK::CommonMisc).
inline std::string error_code_text(unsigned long code) {
    switch (code) {
    case vtkErrorCode::FileNotFoundError:
        return "file not found";
    case vtkErrorCode::CannotOpenFileError:
        return "cannot open the file";
    case vtkErrorCode::UnrecognizedFileTypeError:
        return "unrecognized file type";
    case vtkErrorCode::PrematureEndOfFileError:
        return "premature end of file";
    case vtkErrorCode::FileFormatError:
        return "invalid file format";
    case vtkErrorCode::NoFileNameError:
        return "no file name";
    case vtkErrorCode::OutOfDiskSpaceError:
        return "out of disk space";
    default: // below FirstVTKErrorCode, VTK passes the system's errno on (EFBIG, EIO, ...)
        return code > 0 && code < vtkErrorCode::FirstVTKErrorCode
                   ? std::string(std::strerror(static_cast<int>(code)))
                   : fmt::format("VTK error code {}", code);
    }
}

} // namespace frana::io::detail
